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
