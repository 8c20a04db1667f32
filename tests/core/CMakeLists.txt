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
  batch)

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
