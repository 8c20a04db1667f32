cmake_minimum_required(VERSION 3.18)
project(quadwind VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(QUADWIND_WERROR "Treat warnings as errors" OFF)
option(QUADWIND_TESTS "Build the tests" ON)
option(QUADWIND_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# determinism: no fused multiply-add contraction, no fast-math
add_compile_options(-ffp-contract=off -fno-fast-math -fno-math-errno)
# the state vectors are short (13 doubles): auto-vectorised loops with their
# peeling and store-forwarding stalls run slower than scalar code (docs/performance.md)
add_compile_options(-fno-tree-vectorize)
# snprintf truncation is handled where it matters; the warning is noise here
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion)
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-format-truncation)
endif()
# the stages' masks (src/lane/lanes.h) are combined with & and | at every width: at width 1
# they are C comparisons, which clang would have joined with && and ||
if(CMAKE_C_COMPILER_ID MATCHES "Clang")
  add_compile_options(-Wno-bitwise-instead-of-logical)
endif()
if(QUADWIND_WERROR)
  add_compile_options(-Werror)
endif()
option(QUADWIND_FUZZ "Build the libFuzzer harness (clang; implies coverage instrumentation)" OFF)
if(QUADWIND_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(QUADWIND_SANITIZE)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
option(QUADWIND_TSAN "Build everything with ThreadSanitizer" OFF)
if(QUADWIND_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
# POSIX for the tools (strtok_r, strcasecmp, mkdir, ...)
add_compile_definitions(_POSIX_C_SOURCE=200809L)

set(QW_CORE_SOURCES
  src/rng.c src/rotation.c src/linalg.c src/model.c src/params.c src/reference.c
  src/aero.c src/mixer.c src/rigid_body.c src/sim.c src/stats.c src/sensors.c
  src/control.c src/control_se3.c src/control_indi.c
  src/wind/shear.c src/wind/gust.c src/wind/dryden_paper.c src/wind/wind.c src/wind/wind_compile.c
  src/wind/turbulence.c src/wind/turb_noise.c src/wind/dryden_mil.c src/wind/von_karman.c
  src/wind/turb_params.c src/wind/field.c
  src/batch/batch.c src/batch/batch_params.c src/batch/batch_w1.c src/batch/batch_w2.c
  src/batch/batch_w4.c src/batch/batch_w8.c src/batch/batch_w2_lanes.c src/batch/batch_w4_lanes.c
  src/batch/batch_w8_lanes.c)
# (src/batch/batch_w4.c and batch_w8.c set their own targets, AVX2 and AVX-512, on x86-64 only;
# src/batch/batch.c picks the width at run time, so the library runs where they are absent)

include(CheckIPOSupported)
check_ipo_supported(RESULT QW_IPO OUTPUT QW_IPO_MSG LANGUAGES C)
option(QUADWIND_LTO "Link-time optimisation of the core (Release)" ON)
if(QW_IPO AND QUADWIND_LTO AND NOT QUADWIND_SANITIZE AND NOT QUADWIND_TSAN AND CMAKE_BUILD_TYPE STREQUAL "Release")
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
endif()

add_library(quadwind_obj OBJECT ${QW_CORE_SOURCES})
target_include_directories(quadwind_obj PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_target_properties(quadwind_obj PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(quadwind_static STATIC $<TARGET_OBJECTS:quadwind_obj>)
set_target_properties(quadwind_static PROPERTIES OUTPUT_NAME quadwind)
target_include_directories(quadwind_static PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadwind_static PUBLIC m)

add_library(quadwind_shared SHARED $<TARGET_OBJECTS:quadwind_obj>)
set_target_properties(quadwind_shared PROPERTIES OUTPUT_NAME quadwind VERSION ${PROJECT_VERSION} SOVERSION 0)
target_include_directories(quadwind_shared PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadwind_shared PUBLIC m)

# ---------------------------------------------------------------- install
# headers, libraries, quadwind.pc, the CMake package; fat LTO objects in the archive
include(cmake/install.cmake)

# ---------------------------------------------------------------- the tool side
# Layers, each its own folder, library and header (docs/architecture.md); every
# arrow points down:
#   tools/quadwind (the quadwind program) -> campaign/, plot/ -> io/ -> the core
#   campaign/ and the Python package -> fleet/ (the executor) -> the core
option(QUADWIND_MPI "quadwind sweep across MPI ranks (mpirun -np K quadwind sweep FILE)" OFF)
find_package(Threads REQUIRED)
if(QUADWIND_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
endif()
add_subdirectory(fleet)     # quadwind_fleet: many flights on threads, batched where they can
add_subdirectory(io)        # quadwind_io: scenario files, run output, shared helpers
add_subdirectory(campaign)  # quadwind_campaign: sweeps and Monte Carlo on threads and MPI
add_subdirectory(plot)      # quadwind_plot: gnuplot figures and the report
add_subdirectory(sitl)      # quadwind_sitl: PX4 and ArduPilot in the loop (docs/sitl.md)
add_subdirectory(tools/quadwind)
# the Python package's extension (python/CMakeLists.txt); python/setup.py turns it on
option(QUADWIND_PYTHON "Build the Python extension quadwind._core (python/)" OFF)
if(QUADWIND_PYTHON)
  add_subdirectory(python)
endif()

add_executable(quadwind-bench bench/bench.c bench/bench_campaign.c bench/bench_batch.c)
# quadwind-bench --campaign: campaign throughput on 1 and on all cores
target_link_libraries(quadwind-bench PRIVATE quadwind_campaign quadwind_static)
# instructions per step under callgrind (scripts/instr-per-step.sh)
add_executable(instr_step bench/instr_step.c)
target_link_libraries(instr_step PRIVATE quadwind_static)
install(TARGETS quadwind-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# the embedding examples: the core alone, linked against the shared library as
# a user would; and a scenario file through the io library
add_executable(embed_hover examples/embed_hover.c)
target_link_libraries(embed_hover PRIVATE quadwind_shared Threads::Threads)
# the hexacopter preset through the library API
add_executable(hexacopter examples/hexacopter.c)
target_link_libraries(hexacopter PRIVATE quadwind_shared)
add_executable(load_scenario examples/load_scenario.c)
target_link_libraries(load_scenario PRIVATE quadwind_io)
# your own controller through the control interface (docs/controllers.md)
add_executable(custom_controller examples/custom_controller.c)
target_link_libraries(custom_controller PRIVATE quadwind_shared m)
add_executable(wrap_cascade examples/wrap_cascade.c)
target_link_libraries(wrap_cascade PRIVATE quadwind_shared m)

enable_testing()
# test time limits: sanitizer builds run several times slower
if(QUADWIND_SANITIZE OR QUADWIND_TSAN)
  set(QW_TSCALE 6)
else()
  set(QW_TSCALE 1)
endif()
foreach(t 60 120 180 300)
  math(EXPR QW_T${t} "${t} * ${QW_TSCALE}")
endforeach()
if(QUADWIND_TESTS)
  foreach(dir tests/core tests/fleet tests/io tests/vehicles tests/cli tests/plot tests/wind tests/campaign tests/fuzz tests/determinism tests/viewer tests/install tests/docs tests/sitl)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
  # the controller examples check their own result (exit 1 if the vehicle does not hold)
  foreach(ex custom_controller wrap_cascade)
    add_test(NAME example_${ex} COMMAND ${ex})
    set_tests_properties(example_${ex} PROPERTIES TIMEOUT ${QW_T60} LABELS examples)
  endforeach()
endif()
