# The linux64 FMU binaries against an old glibc (docs/platforms.md): built and linked by
# `zig cc -target x86_64-linux-gnu.<T4WS_GLIBC_BASELINE>` (zig from PyPI's ziglang package,
# pinned in requirements.txt), which links against the symbol versions of that glibc, so the
# .so loads on every Linux with that glibc or a newer one (2.17: the manylinux2014 baseline,
# RHEL/CentOS 7 and later). Only the FMU shared libraries (FMI 2.0 and 3.0): the C tests, the
# robustness drivers and the sanitizer tree keep the system compiler. fmu_test/test_glibc.py
# checks the symbol versions (objdump -T).
#   -DT4WS_GLIBC_BASELINE=2.17 (default) | another glibc version | "" (the system compiler,
#   the binaries then need this machine's glibc). Without ziglang importable by the build's
#   Python the system compiler is used, with a message.
set(T4WS_GLIBC_BASELINE "2.17" CACHE STRING
    "glibc the linux64 FMU binaries are linked against (zig cc); empty: the system compiler")
set(T4WS_ZIG "")
if(T4WS_GLIBC_BASELINE AND NOT FMU_SANITIZE AND NOT T4WS_CROSS_WIN64
   AND CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
            "import ziglang, os; print(os.path.join(os.path.dirname(ziglang.__file__), 'zig'))"
    OUTPUT_VARIABLE _zig OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc ERROR_QUIET)
  if(_rc EQUAL 0 AND EXISTS "${_zig}")
    set(T4WS_ZIG "${_zig}")
    message(STATUS "linux64 FMU binaries: zig cc -target x86_64-linux-gnu.${T4WS_GLIBC_BASELINE}")
  else()
    message(STATUS "ziglang is not importable by ${Python3_EXECUTABLE}: the linux64 FMU "
                   "binaries are built by ${CMAKE_C_COMPILER} and need this machine's glibc")
  endif()
endif()

# t4ws_glibc_baseline(<target>): compile and link that shared library with zig cc.
function(t4ws_glibc_baseline target)
  if(NOT T4WS_ZIG)
    return()
  endif()
  set(launcher sh ${CMAKE_CURRENT_SOURCE_DIR}/cmake/zig_cc.sh ${T4WS_ZIG}
      x86_64-linux-gnu.${T4WS_GLIBC_BASELINE} ${CMAKE_BINARY_DIR}/zig-cache)
  string(REPLACE ";" " " launch_link "${launcher}")
  set_target_properties(${target} PROPERTIES
    C_COMPILER_LAUNCHER "${launcher}"
    RULE_LAUNCH_LINK "${launch_link}")
  # the FMI 3.0 standard headers (fmi3FunctionTypes.h) declare two callback types with ()
  # that clang's -Wpedantic calls deprecated; gcc's warning set, the project's, has no such
  # warning (-Wstrict-prototypes is not in -Wall -Wextra -Wpedantic for gcc)
  target_compile_options(${target} PRIVATE -Wno-strict-prototypes)
endfunction()
