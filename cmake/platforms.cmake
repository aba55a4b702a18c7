# Platforms inside every FMU: binaries/linux64/<id>.so from this tree and
# binaries/win64/<id>.dll from a second CMake tree, build/win64/, cross-compiled with
# mingw-w64 (toolchain file cmake/mingw-w64-x86_64.cmake). Included by CMakeLists.txt after
# add_fmu() is defined; add_fmu() calls t4ws_platform_binaries() and t4ws_platform_target()
# below, and CMakeLists.txt calls t4ws_win64_tree() once after the last add_fmu().
#
#   T4WS_WIN64=AUTO (default): the win64 tree is built when x86_64-w64-mingw32-gcc is found
#   (`apt-get install gcc-mingw-w64-x86-64`, scripts/install_deps.sh); ON: required; OFF: never.
# The sanitizer tree (FMU_SANITIZE) is host-only. In the win64 tree itself the host C tests
# and robustness drivers (dlopen, pthreads) are not built; fmu_run (fmu_test/c/fmu_run.c) is.

if(CMAKE_SYSTEM_NAME STREQUAL "Windows")
  set(T4WS_CROSS_WIN64 ON)
  set(T4WS_HOST_PLATFORM win64)
elseif(CMAKE_SYSTEM_NAME STREQUAL "Darwin")
  set(T4WS_CROSS_WIN64 OFF)
  set(T4WS_HOST_PLATFORM darwin64)
else()
  set(T4WS_CROSS_WIN64 OFF)
  set(T4WS_HOST_PLATFORM linux64)
endif()

if(T4WS_CROSS_WIN64)
  # mingw-w64's <math.h> classification macros trip -Wfloat-conversion: see the header.
  add_compile_options(-include ${CMAKE_CURRENT_LIST_DIR}/mingw_math_fix.h)
  set(T4WS_WIN64_ENABLED OFF)
else()
  set(T4WS_WIN64 AUTO CACHE STRING "Also build win64 binaries with mingw-w64: AUTO, ON or OFF")
  set_property(CACHE T4WS_WIN64 PROPERTY STRINGS AUTO ON OFF)
  find_program(T4WS_MINGW_CC x86_64-w64-mingw32-gcc)
  set(T4WS_WIN64_ENABLED OFF)
  if(FMU_SANITIZE OR T4WS_WIN64 STREQUAL "OFF")
  elseif(T4WS_MINGW_CC)
    set(T4WS_WIN64_ENABLED ON)
  elseif(T4WS_WIN64 STREQUAL "ON")
    message(FATAL_ERROR "T4WS_WIN64=ON but x86_64-w64-mingw32-gcc is not installed "
                        "(scripts/install_deps.sh installs it)")
  else()
    message(STATUS "x86_64-w64-mingw32-gcc not found: the FMUs get no win64 binary "
                   "(scripts/install_deps.sh installs it)")
  endif()
endif()

if(T4WS_WIN64_ENABLED)
  set(T4WS_WIN64_DIR ${CMAKE_CURRENT_BINARY_DIR}/win64)
endif()
include(ExternalProject)
if(POLICY CMP0225)
  cmake_policy(SET CMP0225 NEW)  # no install step anyway
endif()

# t4ws_win64_tree(): called once after the last add_fmu(). The win64 tree, whose products
# are the DLLs of the FMUs add_fmu() registered (the registry's names) and fmu_run.exe.
# Rebuilt (incrementally) on every build of this tree: its sources are this tree's.
function(t4ws_win64_tree)
  if(NOT T4WS_WIN64_ENABLED)
    return()
  endif()
  get_property(names GLOBAL PROPERTY T4WS_FMU_NAMES)
  set(dlls ${T4WS_WIN64_DIR}/fmu_run.exe)
  foreach(n ${names})
    list(APPEND dlls ${T4WS_WIN64_DIR}/lib/${n}.dll)
  endforeach()
  ExternalProject_Add(t4ws_win64
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
    BINARY_DIR ${T4WS_WIN64_DIR}
    PREFIX ${CMAKE_CURRENT_BINARY_DIR}/win64-stamp
    CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/cmake/mingw-w64-x86_64.cmake
               -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
               -DPython3_EXECUTABLE=${Python3_EXECUTABLE}
               -DFMI2_INCLUDE_DIR=${FMI2_INCLUDE_DIR}
    BUILD_ALWAYS ON
    INSTALL_COMMAND ""
    BUILD_BYPRODUCTS ${dlls}
    USES_TERMINAL_BUILD ON)
endfunction()

# t4ws_platform_binaries(<id> <args var> <deps var>): package_fmu.py's --binary arguments
# for FMU <id> (platform=file) and the files they need.
function(t4ws_platform_binaries NAME args_var deps_var)
  set(args --binary ${T4WS_HOST_PLATFORM}=$<TARGET_FILE:${NAME}>)
  set(deps "")
  if(T4WS_WIN64_ENABLED)
    list(APPEND args --binary win64=${T4WS_WIN64_DIR}/lib/${NAME}.dll)
    list(APPEND deps ${T4WS_WIN64_DIR}/lib/${NAME}.dll)
  endif()
  set(${args_var} ${args} PARENT_SCOPE)
  set(${deps_var} ${deps} PARENT_SCOPE)
endfunction()

# t4ws_platform_target(<id>): after FMU <id>'s targets exist.
function(t4ws_platform_target NAME)
  if(T4WS_CROSS_WIN64)
    # <id>.dll beside nothing: libgcc linked in (no libgcc_s_seh-1.dll); the compiler's
    # win32 thread model needs no libwinpthread-1.dll. Imports: KERNEL32.dll, msvcrt.dll.
    set_target_properties(${NAME} PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/lib)
    target_link_options(${NAME} PRIVATE -static-libgcc -s)
  elseif(T4WS_WIN64_ENABLED)
    add_dependencies(${NAME}_fmu t4ws_win64)
  endif()
endfunction()

# fmu_run: the scenario driver (fmu_test/c/fmu_run.c) that loads an FMU binary and runs a
# script of FMI calls; built natively and, as fmu_run.exe, in the win64 tree (run under Wine
# by fmu_test/test_win64.py). Statically linked: nothing to ship beside it.
add_executable(fmu_run ${CMAKE_CURRENT_SOURCE_DIR}/fmu_test/c/fmu_run.c)
target_include_directories(fmu_run PRIVATE ${FMI2_INCLUDE_DIR})
set_target_properties(fmu_run PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_compile_options(fmu_run PRIVATE ${T4WS_WARNINGS})
if(T4WS_CROSS_WIN64)
  target_link_options(fmu_run PRIVATE -static)
else()
  target_link_libraries(fmu_run PRIVATE ${CMAKE_DL_LIBS})
endif()
