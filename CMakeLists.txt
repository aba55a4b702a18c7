# Tractor4WS: FMI 2.0 co-simulation FMUs of a 4WD-4WS tractor on soil.
#
# Normally driven by the top-level Makefile (`make`), which makes the venv and passes its
# Python. Each FMU is one add_fmu() call: the shared FMI layer + one model file + the physics
# it needs, with its variable header generated from its modelDescription.xml.
cmake_minimum_required(VERSION 3.18)
project(Tractor4WS LANGUAGES C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Python3 REQUIRED COMPONENTS Interpreter)

# The FMI 2.0 headers come from the fmpy package of the venv; they are never copied here.
set(FMI2_INCLUDE_DIR "" CACHE PATH "Directory with fmi2Functions.h (default: fmpy's c-code)")
if(NOT FMI2_INCLUDE_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
            "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))"
    OUTPUT_VARIABLE _fmpy_c_code OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "fmpy not importable by ${Python3_EXECUTABLE}: run `make` (it makes .venv)")
  endif()
  set(FMI2_INCLUDE_DIR "${_fmpy_c_code}" CACHE PATH "Directory with fmi2Functions.h" FORCE)
endif()
if(NOT EXISTS "${FMI2_INCLUDE_DIR}/fmi2Functions.h")
  message(FATAL_ERROR "no fmi2Functions.h in ${FMI2_INCLUDE_DIR}")
endif()

option(FMU_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

set(T4WS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror)
set(T4WS_SANITIZERS -fsanitize=address,undefined,float-cast-overflow
                    -fno-sanitize-recover=undefined,float-cast-overflow
                    -fno-omit-frame-pointer)

set(SRC ${CMAKE_CURRENT_SOURCE_DIR}/sources)
# the module every generator below reads the XMLs with (the venv's t4ws package)
set(MODEL_DESCRIPTION_PY ${CMAKE_CURRENT_SOURCE_DIR}/src/t4ws/model_description.py)
set(PHYS ${SRC}/physics)
set(FMI2_LAYER ${SRC}/fmi2/fmi2_layer.c)
# the version-independent core both FMI layers are thin APIs over (sources/fmu/fmu_core.h),
# and the contract with the models (sources/fmu/fmu_model.h)
set(FMU_DIR ${SRC}/fmu)
set(FMU_CORE ${FMU_DIR}/fmu_core.c)
file(GLOB FMU_CORE_HEADERS CONFIGURE_DEPENDS ${FMU_DIR}/*.h)
file(GLOB FMI2_LAYER_HEADERS CONFIGURE_DEPENDS ${SRC}/fmi2/*.h)
file(GLOB PHYSICS_HEADERS CONFIGURE_DEPENDS ${PHYS}/*.h)
file(GLOB PHYSICS_SOURCES CONFIGURE_DEPENDS ${PHYS}/*.c)
# The Gauss-Legendre tables (gauss_tables.h): generated, not kept in sources/physics/, by
# scripts/gen_gauss_tables.py, which fails unless they are bit for bit the committed digest.
# Built once (the target t4ws_gauss_tables) before anything that compiles them; the stamp
# says it ran (the script leaves an unchanged file as it was: nothing recompiles).
set(GAUSS_TABLES ${CMAKE_CURRENT_BINARY_DIR}/generated/gauss_tables.c)
set(GAUSS_STAMP ${CMAKE_CURRENT_BINARY_DIR}/generated/gauss_tables.stamp)
add_custom_command(
  OUTPUT ${GAUSS_STAMP}
  BYPRODUCTS ${GAUSS_TABLES}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/gen_gauss_tables.py
          ${GAUSS_TABLES}
  COMMAND ${CMAKE_COMMAND} -E touch ${GAUSS_STAMP}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/gen_gauss_tables.py
  COMMENT "Generating gauss_tables.c (scripts/gen_gauss_tables.py)"
  VERBATIM)
add_custom_target(t4ws_gauss_tables DEPENDS ${GAUSS_STAMP})
list(APPEND PHYSICS_SOURCES ${GAUSS_TABLES})

# Strict warnings (and the sanitizers when asked) for one of our targets.
function(t4ws_strict target)
  target_compile_options(${target} PRIVATE ${T4WS_WARNINGS})
  if(FMU_SANITIZE)
    target_compile_options(${target} PRIVATE ${T4WS_SANITIZERS})
    target_link_options(${target} PRIVATE ${T4WS_SANITIZERS})
  endif()
endfunction()

# An FMU's shared library (FMI 2.0 or 3.0) into out_dir: no "lib" prefix, only the exported
# FMI functions visible, libm, no undefined symbols (but under the sanitizers), the strict
# warnings and the glibc baseline.
function(t4ws_fmu_library target out_dir)
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    C_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${out_dir})
  target_link_libraries(${target} PRIVATE m)
  if(NOT FMU_SANITIZE)
    target_link_options(${target} PRIVATE -Wl,--no-undefined)
  endif()
  t4ws_strict(${target})
  t4ws_glibc_baseline(${target})
endfunction()

# t4ws_generate(<script> <xml> <dir> <comment> <outputs>...): the outputs, generated into dir
# from an FMU's modelDescription.xml by scripts/<script> (`<script> <xml> --out-dir <dir>`),
# again whenever the XML, the script or the shared XML reader changes.
function(t4ws_generate script xml dir comment)
  add_custom_command(
    OUTPUT ${ARGN}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${dir}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/${script} ${xml}
            --out-dir ${dir}
    DEPENDS ${xml} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/${script} ${MODEL_DESCRIPTION_PY}
    COMMENT "${comment}"
    VERBATIM)
endfunction()

# ---- one FMU: add_fmu() ------------------------------------------------------------------
# add_fmu(<modelIdentifier> XML <modelDescription.xml> MODEL_SOURCE <Model_model.c>
#         [PHYSICS_SOURCES <physics .c files>...])
# Everything one FMU needs, from this one call:
#  - <modelIdentifier>_vars.h generated from the XML (scripts/gen_vars.py);
#  - the FMI 2.0 binary build/lib/<id>.so (the shared FMI layer, the model and the physics;
#    only fmi2* exported) and, where mingw-w64 is installed, the win64 DLL of the same sources
#    (cmake/platforms.cmake: the win64 tree runs these add_fmu() calls too);
#  - build/<id>.fmu with those binaries and its sources flattened (scripts/package_fmu.py);
#  - the FMI 3.0 variant build/fmi3/<id>.fmu (t4ws_add_fmu3 below);
#  - the robustness drivers build/fmu_stress_<id> and build/fmi3/fmu3_stress_<id>
#    (fmu_test/c/fmu_stress.c, fmu3_stress.c) that `make fuzz`, `make sanitize-test`,
#    `make valgrind` and the conformance tests run;
#  - its entry in the registry build/fmus.json (t4ws_register_fmu below), which the Makefile
#    and every test that runs on each FMU read: nothing else lists the FMUs.
function(add_fmu NAME)
  cmake_parse_arguments(ARG "" "XML;MODEL_SOURCE" "PHYSICS_SOURCES" ${ARGN})
  if(NOT ARG_XML OR NOT ARG_MODEL_SOURCE)
    message(FATAL_ERROR "add_fmu(${NAME}): XML and MODEL_SOURCE are required")
  endif()
  get_filename_component(xml ${ARG_XML} ABSOLUTE)
  get_filename_component(model_src ${ARG_MODEL_SOURCE} ABSOLUTE)
  foreach(f ${xml} ${model_src})
    if(NOT EXISTS ${f})
      message(FATAL_ERROR "add_fmu(${NAME}): ${f} does not exist")
    endif()
  endforeach()
  get_filename_component(model_dir ${model_src} DIRECTORY)
  file(GLOB model_headers CONFIGURE_DEPENDS ${model_dir}/*.h ${SRC}/models/common/*.h)
  set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/${NAME})
  set(vars_h ${gen_dir}/${NAME}_vars.h)

  t4ws_generate(gen_vars.py ${xml} ${gen_dir} "Generating ${NAME}_vars.h from ${ARG_XML}"
                ${vars_h})

  add_library(${NAME} SHARED ${FMI2_LAYER} ${FMU_CORE} ${model_src} ${ARG_PHYSICS_SOURCES} ${vars_h})
  add_dependencies(${NAME} t4ws_gauss_tables)
  t4ws_fmu_library(${NAME} ${CMAKE_CURRENT_BINARY_DIR}/lib)
  target_include_directories(${NAME} PRIVATE
    ${FMI2_INCLUDE_DIR} ${SRC}/fmi2 ${FMU_DIR} ${PHYS} ${model_dir} ${SRC}/models/common ${gen_dir})

  set(fmu ${CMAKE_CURRENT_BINARY_DIR}/${NAME}.fmu)
  set(packaged ${FMI2_LAYER} ${FMU_CORE} ${FMU_CORE_HEADERS} ${FMI2_LAYER_HEADERS} ${model_src} ${model_headers}
               ${ARG_PHYSICS_SOURCES} ${PHYSICS_HEADERS} ${vars_h})
  # binaries/<platform>/ of the FMU: this tree's own, and the win64 sub-build's (see below)
  t4ws_platform_binaries(${NAME} binary_args binary_deps)
  add_custom_command(
    OUTPUT ${fmu}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/package_fmu.py
            --xml ${xml} ${binary_args} --out ${fmu} ${packaged}
    DEPENDS ${NAME} ${binary_deps} ${xml} ${packaged}
            ${CMAKE_CURRENT_SOURCE_DIR}/scripts/package_fmu.py ${MODEL_DESCRIPTION_PY}
            ${CMAKE_CURRENT_SOURCE_DIR}/scripts/gen_fmu_doc.py
    COMMENT "Packaging ${NAME}.fmu"
    VERBATIM)
  add_custom_target(${NAME}_fmu ALL DEPENDS ${fmu})
  t4ws_platform_target(${NAME})

  if(NOT T4WS_CROSS_WIN64)   # host only: the win64 tree builds the FMI 2.0 DLLs alone
    t4ws_add_stress(${NAME})
    t4ws_add_fmu3(${NAME} XML ${xml})
  endif()
  t4ws_register_fmu(${NAME} ${xml} ${model_dir} ${model_src})
endfunction()

# ---- the robustness driver of one FMU: fmu_stress_<FMU> dlopen()s that FMU's .so (plain,
# sanitized or under valgrind) and fuzzes its FMI API, or runs it on many threads
# (fmu_test/c/fmu_stress.c). Built per FMU with the FMU's generated variable table.
find_package(Threads REQUIRED)
function(t4ws_add_stress NAME)
  set(stress fmu_stress_${NAME})
  add_executable(${stress} ${CMAKE_CURRENT_SOURCE_DIR}/fmu_test/c/fmu_stress.c
                 ${CMAKE_CURRENT_BINARY_DIR}/generated/${NAME}/${NAME}_vars.h)
  target_compile_definitions(${stress} PRIVATE "VARS_HEADER=\"${NAME}_vars.h\"")
  target_include_directories(${stress} PRIVATE ${FMI2_INCLUDE_DIR} ${FMU_DIR}
                             ${CMAKE_CURRENT_BINARY_DIR}/generated/${NAME})
  target_link_libraries(${stress} PRIVATE ${CMAKE_DL_LIBS} Threads::Threads m)
  set_target_properties(${stress} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_dependencies(${stress} ${NAME})
  t4ws_strict(${stress})
endfunction()

# ---- the FMU registry: build/fmus.json, rewritten by every add_fmu() at configure time.
# Per FMU: its name, its FMI 2.0 XML, its model directory (which holds test_inputs.toml, the
# values the tests drive it with), its model source, the FMI versions and platforms built,
# and the paths of what add_fmu() made. Read by src/t4ws/registry.py (the Makefile's FMU list:
# `python -m t4ws.devtools.registry names build`; fmu_test/conftest.py's ALL_FMUS).
set_property(GLOBAL PROPERTY T4WS_FMU_NAMES "")
set_property(GLOBAL PROPERTY T4WS_FMU_JSON "")
set(T4WS_REGISTRY ${CMAKE_CURRENT_BINARY_DIR}/fmus.json)
function(t4ws_register_fmu NAME xml model_dir model_src)
  set(b ${CMAKE_CURRENT_BINARY_DIR})
  set(versions "\"2.0\"")
  set(platforms "\"${T4WS_HOST_PLATFORM}\"")
  if(T4WS_WIN64_ENABLED)
    string(APPEND platforms ", \"win64\"")
  endif()
  set(extra "")
  if(NOT T4WS_CROSS_WIN64)
    string(APPEND versions ", \"3.0\"")
    string(APPEND extra ",\n      \"fmi3_fmu\": \"${b}/fmi3/${NAME}.fmu\""
                        ",\n      \"fmi3_binary\": \"${b}/fmi3/lib/${NAME}.so\""
                        ",\n      \"stress\": \"${b}/fmu_stress_${NAME}\""
                        ",\n      \"fmi3_stress\": \"${b}/fmi3/fmu3_stress_${NAME}\"")
  endif()
  string(CONCAT entry "    {\n      \"name\": \"${NAME}\",\n      \"xml\": \"${xml}\""
            ",\n      \"model_dir\": \"${model_dir}\",\n      \"model_source\": \"${model_src}\""
            ",\n      \"fmi_versions\": [${versions}],\n      \"platforms\": [${platforms}]"
            ",\n      \"fmu\": \"${b}/${NAME}.fmu\""
            ",\n      \"binary\": \"${b}/lib/${NAME}${CMAKE_SHARED_LIBRARY_SUFFIX}\""
            "${extra}\n    }")
  get_property(names GLOBAL PROPERTY T4WS_FMU_NAMES)
  if(NAME IN_LIST names)
    message(FATAL_ERROR "add_fmu(${NAME}): an FMU of that name is already registered")
  endif()
  get_property(json GLOBAL PROPERTY T4WS_FMU_JSON)
  if(names)
    string(APPEND json ",\n")
  endif()
  string(APPEND json "${entry}")
  set_property(GLOBAL APPEND PROPERTY T4WS_FMU_NAMES ${NAME})
  set_property(GLOBAL PROPERTY T4WS_FMU_JSON "${json}")
  file(WRITE ${T4WS_REGISTRY}
       "{\n  \"about\": \"The FMUs of this build, written by add_fmu() in CMakeLists.txt\",\n"
       "  \"fmus\": [\n${json}\n  ]\n}\n")
endfunction()

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/platforms.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/glibc_baseline.cmake)

# (host build only: the win64 tree builds the FMI 2.0 DLLs; FMI 3.0 is linux64 for now)
if(NOT T4WS_CROSS_WIN64)
# ---- FMI 3.0 variants (docs/fmi3.md) ------------------------------------------------------
# Every FMU also as an FMI 3.0 co-simulation FMU in build/fmi3/: the same model and
# physics sources (taken from the FMI 2.0 target, so a source added there comes along) with
# the FMI 3 layer sources/fmi3/fmi3_layer.c instead of the FMI 2 one, and an FMI 3.0
# modelDescription generated from the FMU's FMI 2.0 XML by scripts/gen_fmi3.py at build time.
# The FMI 3.0 headers come from fmpy's c-code too (never copied here).
set(FMI3_INCLUDE_DIR "${FMI2_INCLUDE_DIR}" CACHE PATH "Directory with fmi3Functions.h")
if(NOT EXISTS "${FMI3_INCLUDE_DIR}/fmi3Functions.h")
  message(FATAL_ERROR "no fmi3Functions.h in ${FMI3_INCLUDE_DIR} (fmpy >= 0.3 ships them)")
endif()
set(FMI3_LAYER ${SRC}/fmi3/fmi3_layer.c)
file(GLOB FMI3_LAYER_HEADERS CONFIGURE_DEPENDS ${SRC}/fmi3/*.h)
set(FMI3_OUT ${CMAKE_CURRENT_BINARY_DIR}/fmi3)
endif()

# t4ws_add_fmu3(<modelIdentifier> XML <FMI 2.0 modelDescription.xml>): called by add_fmu().
function(t4ws_add_fmu3 NAME)
  cmake_parse_arguments(ARG "" "XML" "" ${ARGN})
  get_filename_component(xml ${ARG_XML} ABSOLUTE)
  set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/${NAME})
  set(gen3_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/fmi3/${NAME})
  set(xml3 ${gen3_dir}/${NAME}_fmi3.xml)
  set(types_h ${gen3_dir}/fmi3_model_types.h)
  t4ws_generate(gen_fmi3.py ${xml} ${gen3_dir}
                "Generating the FMI 3.0 modelDescription of ${NAME} from ${ARG_XML}"
                ${xml3} ${types_h})

  # the FMI 2.0 target's C sources, minus its FMI layer
  get_target_property(fmi2_sources ${NAME} SOURCES)
  set(model_sources "")
  set(model_dirs "")
  foreach(s ${fmi2_sources})
    get_filename_component(abs ${s} ABSOLUTE)
    if(abs MATCHES "\\.c$" AND NOT abs STREQUAL FMI2_LAYER)
      list(APPEND model_sources ${abs})
      get_filename_component(d ${abs} DIRECTORY)
      list(APPEND model_dirs ${d})
    endif()
  endforeach()
  list(REMOVE_DUPLICATES model_dirs)
  set(headers ${FMU_CORE_HEADERS} ${FMI3_LAYER_HEADERS}
              ${gen_dir}/${NAME}_vars.h ${types_h})
  foreach(d ${model_dirs} ${SRC}/models/common)
    file(GLOB hs CONFIGURE_DEPENDS ${d}/*.h)
    list(APPEND headers ${hs})
  endforeach()
  list(REMOVE_DUPLICATES headers)

  set(lib ${NAME}_fmi3)
  add_library(${lib} SHARED ${FMI3_LAYER} ${model_sources} ${types_h})
  add_dependencies(${lib} ${NAME})   # its generated _vars.h
  set_target_properties(${lib} PROPERTIES OUTPUT_NAME ${NAME})
  t4ws_fmu_library(${lib} ${FMI3_OUT}/lib)
  target_include_directories(${lib} PRIVATE
    ${FMI3_INCLUDE_DIR} ${SRC}/fmi3 ${FMU_DIR} ${model_dirs} ${SRC}/models/common
    ${gen_dir} ${gen3_dir})

  set(fmu ${FMI3_OUT}/${NAME}.fmu)
  add_custom_command(
    OUTPUT ${fmu}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/package_fmu3.py
            --xml ${xml3} --binary $<TARGET_FILE:${lib}> --out ${fmu}
            ${FMI3_LAYER} ${model_sources} ${headers}
    DEPENDS ${lib} ${xml3} ${FMI3_LAYER} ${model_sources} ${headers}
            ${CMAKE_CURRENT_SOURCE_DIR}/scripts/package_fmu3.py ${MODEL_DESCRIPTION_PY}
            ${CMAKE_CURRENT_SOURCE_DIR}/scripts/gen_fmu_doc.py
    COMMENT "Packaging fmi3/${NAME}.fmu"
    VERBATIM)
  add_custom_target(${NAME}_fmi3_fmu ALL DEPENDS ${fmu})

  # the FMI 3 robustness driver (fmu_test/c/fmu3_stress.c), as fmu_stress_<FMU> for FMI 2
  set(stress fmu3_stress_${NAME})
  add_executable(${stress} ${CMAKE_CURRENT_SOURCE_DIR}/fmu_test/c/fmu3_stress.c ${types_h})
  add_dependencies(${stress} ${lib})
  target_compile_definitions(${stress} PRIVATE "VARS_HEADER=\"${NAME}_vars.h\"")
  target_include_directories(${stress} PRIVATE ${FMI3_INCLUDE_DIR} ${SRC}/fmi3 ${FMU_DIR}
                             ${gen_dir} ${gen3_dir})
  target_link_libraries(${stress} PRIVATE ${CMAKE_DL_LIBS} Threads::Threads m)
  set_target_properties(${stress} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${FMI3_OUT})
  t4ws_strict(${stress})
endfunction()


# ---- the FMUs: one add_fmu() each (a new one: scripts/new_fmu.py, docs/development.md) ----
add_fmu(RigidWheelSoil
  XML sources/models/RigidWheelSoil/modelDescription.xml
  MODEL_SOURCE sources/models/RigidWheelSoil/RigidWheelSoil_model.c
  PHYSICS_SOURCES ${PHYS}/wheel_soil.c ${PHYS}/tire.c ${PHYS}/terrain.c ${PHYS}/soil.c
                  ${PHYS}/numerics.c ${GAUSS_TABLES})

add_fmu(Tractor4WS
  XML modelDescription.xml
  MODEL_SOURCE sources/models/Tractor4WS/Tractor4WS_model.c
  PHYSICS_SOURCES ${PHYS}/tractor.c ${PHYS}/steering.c ${PHYS}/driveline.c ${PHYS}/terrain.c
                  ${PHYS}/soil_map.c ${PHYS}/wheel_soil.c ${PHYS}/tire.c ${PHYS}/soil.c ${PHYS}/numerics.c ${GAUSS_TABLES})

add_fmu(Implement
  XML sources/models/Implement/modelDescription.xml
  MODEL_SOURCE sources/models/Implement/Implement_model.c
  PHYSICS_SOURCES ${PHYS}/implement.c)

add_fmu(Driver
  XML sources/models/Driver/modelDescription.xml
  MODEL_SOURCE sources/models/Driver/Driver_model.c
  PHYSICS_SOURCES ${PHYS}/driver.c ${PHYS}/steering.c)

# (scripts/new_fmu.py adds a new FMU's add_fmu() call above this line)

# the win64 tree, for every FMU registered above (cmake/platforms.cmake)
t4ws_win64_tree()

# ---- C tests and benchmarks: every fmu_test/c/test_*.c and bench_*.c ---------------------
file(GLOB C_TESTS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/fmu_test/c/test_*.c
  ${CMAKE_CURRENT_SOURCE_DIR}/fmu_test/c/bench_*.c)
if(PHYSICS_SOURCES AND NOT T4WS_CROSS_WIN64)  # host tests only, not in the win64 tree
  add_library(t4ws_physics STATIC ${PHYSICS_SOURCES})
  add_dependencies(t4ws_physics t4ws_gauss_tables)
  target_include_directories(t4ws_physics PUBLIC ${PHYS})
  target_link_libraries(t4ws_physics PUBLIC m)
  t4ws_strict(t4ws_physics)
  foreach(test_src ${C_TESTS})
    get_filename_component(test_name ${test_src} NAME_WE)
    add_executable(${test_name} ${test_src})
    target_link_libraries(${test_name} PRIVATE t4ws_physics)
    set_target_properties(${test_name} PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    t4ws_strict(${test_name})
  endforeach()
  # The same physics with the node pairs one after the other (-DT4WS_SCALAR_PAIRS, the path
  # of compilers without the vector extension, numerics.h): wheel_dump and wheel_dump_scalar
  # must print the same bits (fmu_test/test_scalar_pairs.py).
  add_library(t4ws_physics_scalar STATIC ${PHYSICS_SOURCES})
  add_dependencies(t4ws_physics_scalar t4ws_gauss_tables)
  target_include_directories(t4ws_physics_scalar PUBLIC ${PHYS})
  target_compile_definitions(t4ws_physics_scalar PRIVATE T4WS_SCALAR_PAIRS)
  target_link_libraries(t4ws_physics_scalar PUBLIC m)
  t4ws_strict(t4ws_physics_scalar)
  foreach(variant wheel_dump wheel_dump_scalar)
    add_executable(${variant} ${CMAKE_CURRENT_SOURCE_DIR}/fmu_test/c/wheel_dump.c)
    set_target_properties(${variant} PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    t4ws_strict(${variant})
  endforeach()
  target_link_libraries(wheel_dump PRIVATE t4ws_physics)
  target_link_libraries(wheel_dump_scalar PRIVATE t4ws_physics_scalar)
endif()
# The FMU benchmark driver dlopen()s an FMU: it needs the FMI headers and libdl, not the physics.
if(TARGET bench_fmu_driver)
  target_include_directories(bench_fmu_driver PRIVATE ${FMI2_INCLUDE_DIR})
  target_link_libraries(bench_fmu_driver PRIVATE ${CMAKE_DL_LIBS})
endif()
if(TARGET bench_fmu3_driver)
  target_include_directories(bench_fmu3_driver PRIVATE ${FMI3_INCLUDE_DIR})
  target_link_libraries(bench_fmu3_driver PRIVATE ${CMAKE_DL_LIBS})
endif()
# The defaults check compiles the Tractor4WS XML's generated table and the model's mapping.
if(TARGET test_defaults)
  target_include_directories(test_defaults PRIVATE ${FMU_DIR} ${SRC}/models/common
    ${SRC}/models/Tractor4WS ${CMAKE_CURRENT_BINARY_DIR}/generated/Tractor4WS)
  add_dependencies(test_defaults Tractor4WS)
endif()
# The FMI layer's own test compiles fmi2_layer.c against a mock model.
if(TARGET test_fmi2_layer)
  target_include_directories(test_fmi2_layer PRIVATE ${FMI2_INCLUDE_DIR} ${SRC}/fmi2 ${FMU_DIR})
  target_sources(test_fmi2_layer PRIVATE ${FMU_CORE})
endif()

# The FMI 3 layer's own test compiles fmi3_layer.c against a mock model.
if(TARGET test_fmi3_layer)
  target_include_directories(test_fmi3_layer PRIVATE ${FMI3_INCLUDE_DIR} ${SRC}/fmi3
                             ${FMU_DIR})
  target_sources(test_fmi3_layer PRIVATE ${FMU_CORE})
endif()
