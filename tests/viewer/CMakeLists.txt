# The viewer pages in headless Chromium (tests/viewer/test_viewer.py): the paper
# study's report and run pages and a small campaign's page, at 320 and 1920 px.
# Skipped (not failed) where no browser is installed: apt-get install chromium.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(WARNING "tests/viewer: python3 not found; viewer test not registered")
  return()
endif()
add_test(NAME viewer_browser
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_viewer.py
          $<TARGET_FILE:quadwind> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(viewer_browser PROPERTIES TIMEOUT ${QW_T300} SKIP_RETURN_CODE 77 LABELS viewer)

# plot/viewer.c without a browser: pages from small folders, messages on bad input
find_path(QWP_CMOCKA_INCLUDE_DIR NAMES cmocka.h)
find_library(QWP_CMOCKA_LIBRARY NAMES cmocka)
if(QWP_CMOCKA_INCLUDE_DIR AND QWP_CMOCKA_LIBRARY)
  add_executable(test_viewer_files test_viewer_files.c)
  target_include_directories(test_viewer_files PRIVATE ${QWP_CMOCKA_INCLUDE_DIR})
  target_link_libraries(test_viewer_files PRIVATE quadwind_plot ${QWP_CMOCKA_LIBRARY})
  add_test(NAME viewer_files COMMAND test_viewer_files)
  set_tests_properties(viewer_files PROPERTIES TIMEOUT ${QW_T60} LABELS viewer)
endif()
