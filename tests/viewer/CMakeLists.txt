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
