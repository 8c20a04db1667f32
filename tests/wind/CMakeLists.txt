# Wind tests (cmocka): turbulence statistics and spectra (FFTW3), discretisation,
# parameters, shear, gust schedules, validation; the `quadwind wind` command; and two
# programs: wind_spectrum (the table of docs/wind.md) and wind_bench (model speeds).

find_path(WT_CMOCKA_INCLUDE_DIR NAMES cmocka.h)
find_library(WT_CMOCKA_LIBRARY NAMES cmocka)
if(NOT WT_CMOCKA_INCLUDE_DIR OR NOT WT_CMOCKA_LIBRARY)
  message(FATAL_ERROR "cmocka not found (Debian: apt-get install libcmocka-dev)")
endif()
find_path(WT_FFTW3_INCLUDE_DIR NAMES fftw3.h)
find_library(WT_FFTW3_LIBRARY NAMES fftw3)

set(QW_WIND_TESTS turb_discrete turb_params shear_profiles gust_schedule wind_compile
  turb_paths)
if(WT_FFTW3_INCLUDE_DIR AND WT_FFTW3_LIBRARY)
  list(APPEND QW_WIND_TESTS turb_spectra)
else()
  message(WARNING "FFTW3 not found: the wind spectrum test and wind_spectrum are not built")
endif()

foreach(name IN LISTS QW_WIND_TESTS)
  add_executable(wind_test_${name} test_${name}.c)
  target_include_directories(wind_test_${name} PRIVATE ${WT_CMOCKA_INCLUDE_DIR}
                             ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(wind_test_${name} PRIVATE quadwind_static ${WT_CMOCKA_LIBRARY} m)
  add_test(NAME wind_${name} COMMAND wind_test_${name})
  set_tests_properties(wind_${name} PROPERTIES TIMEOUT ${QW_T120} LABELS wind)
endforeach()

if(WT_FFTW3_INCLUDE_DIR AND WT_FFTW3_LIBRARY)
  target_include_directories(wind_test_turb_spectra PRIVATE ${WT_FFTW3_INCLUDE_DIR})
  target_link_libraries(wind_test_turb_spectra PRIVATE ${WT_FFTW3_LIBRARY})
  target_compile_definitions(wind_test_turb_spectra PRIVATE QW_TEST_HAVE_FFTW=1)
  # the measured-against-analytic table of docs/wind.md
  add_executable(wind_spectrum wind_spectrum.c)
  target_include_directories(wind_spectrum PRIVATE ${WT_FFTW3_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}
                             ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(wind_spectrum PRIVATE quadwind_static ${WT_FFTW3_LIBRARY} m)
  target_compile_definitions(wind_spectrum PRIVATE QW_TEST_HAVE_FFTW=1)
endif()

add_executable(wind_bench wind_bench.c)
target_link_libraries(wind_bench PRIVATE quadwind_io quadwind_static m)

# the command-line side: quadwind wind against quadwind run, bad input, the export
set(QW_WIND_CLI_TESTS agree bad_input export)
foreach(t ${QW_WIND_CLI_TESTS})
  add_test(NAME wind_cli_${t}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/wind_cli_test.sh ${t}
            $<TARGET_FILE:quadwind> ${CMAKE_CURRENT_BINARY_DIR}/work_${t})
  set_tests_properties(wind_cli_${t} PROPERTIES TIMEOUT ${QW_T120} LABELS wind)
endforeach()
