# The installed library as an embedder meets it: install to a temporary
# prefix, build examples/embed_hover.c against it through pkg-config and
# through find_package, with gcc, gcc -fno-lto and clang, static and shared.
# Sanitizer and fuzzer builds install instrumented libraries that a plain
# embedder's link cannot use: no test there.
if(QUADWIND_SANITIZE OR QUADWIND_TSAN OR QUADWIND_FUZZ)
  message(STATUS "install test: off in sanitizer and fuzzer builds")
  return()
endif()
add_test(NAME install_embed
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
          ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(install_embed PROPERTIES TIMEOUT ${QW_T300} LABELS install)
