# The command-line tool, tested as a user runs it.
set(QW_CLI_TESTS
  help run_files same_seed bad_input divergence paper presets check params overrides plot no_gnuplot)
foreach(t ${QW_CLI_TESTS})
  add_test(NAME cli_${t}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${t}
            $<TARGET_FILE:quadwind> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work_${t})
endforeach()
foreach(t blame include not_a_file messages big_integers range_nan)
  add_test(NAME cli_input_${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_input_test.sh ${t} $<TARGET_FILE:quadwind> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work_input_${t})
endforeach()

# the embedding example: two threads share one const model per case
add_test(NAME example_embed_hover COMMAND embed_hover)
set_tests_properties(example_embed_hover PROPERTIES
  PASS_REGULAR_EXPRESSION "both     seed 2: ok"
  FAIL_REGULAR_EXPRESSION "diverged")

# the scenario-file example: scenarios/paper_hover.cfg through the io library
add_test(NAME example_load_scenario COMMAND load_scenario WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(example_load_scenario PROPERTIES
  PASS_REGULAR_EXPRESSION "^scenarios/paper_hover.cfg: hover, case both, 60 s: position std x 0\\.0[0-9]+ "
  FAIL_REGULAR_EXPRESSION "diverged")

# how the tool writes its files: long names, write errors, atomic files, the campaign lock, size limit
add_test(NAME cli_output COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_output_test.sh all $<TARGET_FILE:quadwind> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work_output)

# the one option set of every command (tools/quadwind/args.c, docs/cli.md)
foreach(t check_like_run equals_form help did_you_mean sweep_set wind_out max_output include_error)
  add_test(NAME cli_opt_${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_options_test.sh ${t} $<TARGET_FILE:quadwind> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work_opt_${t})
endforeach()

# a run's files as Python and pandas read them: model.json, float columns, the aero columns
foreach(t model_json csv_floats)
  add_test(NAME cli_files_${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_files_test.sh ${t} $<TARGET_FILE:quadwind> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work_files_${t})
  set_tests_properties(cli_files_${t} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# the controllers from the command line: types, rate, delay, sensors, command faults
foreach(t types fault)
  add_test(NAME cli_control_${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_control_test.sh ${t} $<TARGET_FILE:quadwind> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work_control_${t})
endforeach()

# gridded wind fields from the command line (wind.field.*; fixtures from CDL by ncgen)
foreach(t run bad outside sweep)
  add_test(NAME cli_field_${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_field_test.sh ${t} $<TARGET_FILE:quadwind> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work_field_${t})
  set_tests_properties(cli_field_${t} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT ${QW_T120} LABELS cli)
endforeach()
