# The tests of quadwind_plot, the figures and report library (plot/figures.c,
# plot/report.c, defined in plot/CMakeLists.txt). Added from the top level with
# add_subdirectory(tests/plot); paths are relative to this folder.

# sample run folders, flown and written by the io library
add_library(qwp_sample STATIC sample.c)
target_link_libraries(qwp_sample PUBLIC quadwind_io)

# qwp_mkrun: sample folders and the plot/report calls by hand
add_executable(qwp_mkrun mkrun.c)
target_link_libraries(qwp_mkrun PRIVATE qwp_sample quadwind_plot)

# tests (cmocka; zlib to decode the PNGs; gnuplot on the PATH)
find_path(QWP_CMOCKA_INCLUDE_DIR NAMES cmocka.h)
find_library(QWP_CMOCKA_LIBRARY NAMES cmocka)
find_package(ZLIB)
if(NOT QWP_CMOCKA_INCLUDE_DIR OR NOT QWP_CMOCKA_LIBRARY OR NOT ZLIB_FOUND)
  message(WARNING "tests/plot: cmocka or zlib missing (apt-get install libcmocka-dev zlib1g-dev); "
                  "plot tests not built")
  return()
endif()
find_program(QWP_GNUPLOT gnuplot)
if(NOT QWP_GNUPLOT)
  message(WARNING "tests/plot: gnuplot not found (apt-get install gnuplot-nox); the plot tests will fail")
endif()

add_library(qwp_png_check STATIC png_check.c)
target_link_libraries(qwp_png_check PUBLIC ZLIB::ZLIB)

foreach(name plot plot_speed)
  add_executable(test_${name} test_${name}.c)
  target_include_directories(test_${name} PRIVATE ${QWP_CMOCKA_INCLUDE_DIR})
  target_link_libraries(test_${name} PRIVATE quadwind_plot qwp_sample qwp_png_check
                        ${QWP_CMOCKA_LIBRARY} m)
endforeach()
add_test(NAME plot_figures_report COMMAND test_plot)
set_tests_properties(plot_figures_report PROPERTIES TIMEOUT ${QW_T180} LABELS plot)
# test_plot_speed times the plotting of the whole 60 s study (budget 5 s). It is a
# benchmark, run by hand (docs/performance.md), not a test: timings on a shared
# machine are not pass/fail material.
