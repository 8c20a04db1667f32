# The io library's file formats: JSON through jansson (io/json.c), the CSV reader
# (io/csv.c), the tables of timeseries.csv and summary.json (io/run.c). cmocka.
find_path(QWIO_CMOCKA_INCLUDE_DIR NAMES cmocka.h)
find_library(QWIO_CMOCKA_LIBRARY NAMES cmocka)
if(NOT QWIO_CMOCKA_INCLUDE_DIR OR NOT QWIO_CMOCKA_LIBRARY)
  message(WARNING "tests/io: cmocka missing (apt-get install libcmocka-dev); io tests not built")
  return()
endif()
add_executable(test_io_formats test_io_formats.c)
target_include_directories(test_io_formats PRIVATE ${QWIO_CMOCKA_INCLUDE_DIR})
target_link_libraries(test_io_formats PRIVATE quadwind_io ${QWIO_CMOCKA_LIBRARY} m)
add_test(NAME io_formats COMMAND test_io_formats ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(io_formats PROPERTIES TIMEOUT ${QW_T60} LABELS io)

# The wind-field readers (io/field_netcdf.c, io/field_series.c): NetCDF fixtures written by
# ncgen (netcdf-bin) from the test's CDL into its work folder, one file written and read
# back by python3-netcdf4 (skipped without it), CSV series.
find_program(QWIO_NCGEN ncgen)
# python3-netcdf4 (apt) serves the system's python3: that one first
find_program(QWIO_NC_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(QWIO_NC_PYTHON3 python3)
if(NOT QWIO_NCGEN)
  message(WARNING "tests/io: ncgen missing (apt-get install netcdf-bin); io_field not built")
else()
  if(NOT QWIO_NC_PYTHON3)
    set(QWIO_NC_PYTHON3 "")
  endif()
  add_executable(test_field_io test_field_io.c)
  target_include_directories(test_field_io PRIVATE ${QWIO_CMOCKA_INCLUDE_DIR})
  target_link_libraries(test_field_io PRIVATE quadwind_io ${QWIO_CMOCKA_LIBRARY} m)
  add_test(NAME io_field
    COMMAND test_field_io ${CMAKE_CURRENT_BINARY_DIR}/field_work ${QWIO_NCGEN} "${QWIO_NC_PYTHON3}")
  set_tests_properties(io_field PROPERTIES TIMEOUT ${QW_T60} LABELS io)
endif()
