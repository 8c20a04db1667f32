# Core physics unit tests (cmocka). Each test_<module>.c is one executable and
# one ctest test. Link: quadwind_static and libm; test_turbulence also FFTW3.

find_path(CMOCKA_INCLUDE_DIR NAMES cmocka.h)
find_library(CMOCKA_LIBRARY NAMES cmocka)
if(NOT CMOCKA_INCLUDE_DIR OR NOT CMOCKA_LIBRARY)
  message(FATAL_ERROR "cmocka not found (Debian: apt-get install libcmocka-dev)")
endif()

find_path(FFTW3_INCLUDE_DIR NAMES fftw3.h)
find_library(FFTW3_LIBRARY NAMES fftw3)

set(QW_CORE_TESTS
  shear gust turbulence rng rotation dynamics integrator mixer controller params stats study
  controller_limits motor_lag
  control
  sensors
  se3
  indi
  batch
  batch_points
  vmath
  vrng
  field)

foreach(name IN LISTS QW_CORE_TESTS)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.c)
    continue()
  endif()
  add_executable(test_${name} test_${name}.c)
  target_include_directories(test_${name} PRIVATE ${CMOCKA_INCLUDE_DIR} ${PROJECT_SOURCE_DIR}/src
                             ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_${name} PRIVATE quadwind_static ${CMOCKA_LIBRARY} m)
  add_test(NAME core_${name} COMMAND test_${name})
  set_tests_properties(core_${name} PROPERTIES TIMEOUT ${QW_T120} LABELS core)
endforeach()

# test_vmath: src/lane/vmath.h at width 4 and, from the same file compiled again with
# QWT_VMATH_W1, at width 1 (one width per translation unit: lanes.h's types)
if(TARGET test_vmath)
  add_library(test_vmath_w1 OBJECT test_vmath.c)
  target_include_directories(test_vmath_w1 PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(test_vmath_w1 PRIVATE QWT_VMATH_W1=1)
  target_sources(test_vmath PRIVATE $<TARGET_OBJECTS:test_vmath_w1>)
  # 32-byte vectors passed by value without AVX: every such call is inside the test
  target_compile_options(test_vmath PRIVATE -Wno-psabi)
  target_link_options(test_vmath PRIVATE -Wno-psabi)  # the link-time optimiser's too
endif()

# test_vrng: src/lane/vrng.h at widths 1, 2, 4 and 8, the same file compiled again with QWT_VRNG_W
# (each width's instruction set set inside, as src/batch/batch_w4.c and batch_w8.c set it)
if(TARGET test_vrng)
  foreach(w 1 2 4 8)
    add_library(test_vrng_w${w} OBJECT test_vrng.c)
    target_include_directories(test_vrng_w${w} PRIVATE ${PROJECT_SOURCE_DIR}/src
                               ${PROJECT_SOURCE_DIR}/include)
    target_compile_definitions(test_vrng_w${w} PRIVATE QWT_VRNG_W=${w})
    target_compile_options(test_vrng_w${w} PRIVATE -Wno-psabi)
    target_sources(test_vrng PRIVATE $<TARGET_OBJECTS:test_vrng_w${w}>)
  endforeach()
  target_link_options(test_vrng PRIVATE -Wno-psabi)
endif()

# the wind internals (qw_turb_advance, qw_turb_variance) for the turbulence test
target_include_directories(test_turbulence PRIVATE ${PROJECT_SOURCE_DIR}/src)

# the Welch PSD check needs FFTW3 (test only; the library stays libm-only)
if(FFTW3_INCLUDE_DIR AND FFTW3_LIBRARY)
  target_include_directories(test_turbulence PRIVATE ${FFTW3_INCLUDE_DIR})
  target_link_libraries(test_turbulence PRIVATE ${FFTW3_LIBRARY})
  target_compile_definitions(test_turbulence PRIVATE QW_TEST_HAVE_FFTW=1)
else()
  message(WARNING "FFTW3 not found: test_turbulence skips the PSD check")
endif()

# one const model flown on several threads (ThreadSanitizer runs the tests labelled threads)
find_package(Threads REQUIRED)
target_link_libraries(test_control PRIVATE Threads::Threads)
set_tests_properties(core_control PROPERTIES LABELS "core;threads")
# test_se3 flies the vehicle files (vehicles/*.cfg), read through quadwind_io
if(TARGET test_se3)
  target_link_libraries(test_se3 PRIVATE quadwind_io)
  target_compile_definitions(test_se3 PRIVATE QW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
