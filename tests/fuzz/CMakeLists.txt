# The fuzz harness. Always: a replay of the corpus and the kept regression
# inputs through the harness (under the sanitizers when QUADWIND_SANITIZE=ON).
# With clang and -DQUADWIND_FUZZ=ON: the libFuzzer binary fuzz_scenario.
add_executable(fuzz_replay replay.c fuzz_scenario.c)
target_link_libraries(fuzz_replay PRIVATE quadwind_io)
file(GLOB QW_FUZZ_INPUTS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/* ${CMAKE_CURRENT_SOURCE_DIR}/regressions/*)
add_test(NAME fuzz_replay COMMAND fuzz_replay ${QW_FUZZ_INPUTS})
# libconfig 1.5's known leaks on two malformed inputs (lsan.supp): the test carries its
# suppressions, so a sanitizer build's plain ctest passes without LSAN_OPTIONS set by hand
set_tests_properties(fuzz_replay PROPERTIES
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")

if(QUADWIND_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "QUADWIND_FUZZ needs clang: CC=clang cmake -DQUADWIND_FUZZ=ON ...")
  endif()
  add_executable(fuzz_scenario fuzz_scenario.c)
  target_compile_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_scenario PRIVATE quadwind_io)
endif()

# The wind-field reader's harness (fuzz_field.c): its seed corpus (corpus_field/*.nc, made by
# ncgen from the .cdl beside each) replayed always; libFuzzer's fuzz_field with
# -DQUADWIND_FUZZ=ON
add_executable(fuzz_field_replay replay.c fuzz_field.c)
target_link_libraries(fuzz_field_replay PRIVATE quadwind_io)
file(GLOB QW_FUZZ_FIELD_INPUTS ${CMAKE_CURRENT_SOURCE_DIR}/corpus_field/*.nc)
add_test(NAME fuzz_field_replay COMMAND fuzz_field_replay ${QW_FUZZ_FIELD_INPUTS})
set_tests_properties(fuzz_field_replay PROPERTIES TIMEOUT ${QW_T60} LABELS io)
if(QUADWIND_FUZZ)
  add_executable(fuzz_field fuzz_field.c)
  target_compile_options(fuzz_field PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_field PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_field PRIVATE quadwind_io)
endif()
