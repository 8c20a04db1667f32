# quadwind sitl (docs/sitl.md): the MAVLink framing and the parsers, the autopilot's sensors
# and the motor map (cmocka; the fuzz corpus replayed), the bridges against peers of the tests' own on the loopback (test_px4.py,
# test_ardupilot.py: the standard library only), and the command as a user runs it.
find_path(QWS_CMOCKA_INCLUDE_DIR NAMES cmocka.h)
find_library(QWS_CMOCKA_LIBRARY NAMES cmocka)
if(QWS_CMOCKA_INCLUDE_DIR AND QWS_CMOCKA_LIBRARY)
  foreach(t mavlink apsense)
    add_executable(test_sitl_${t} test_${t}.c)
    target_include_directories(test_sitl_${t} PRIVATE ${QWS_CMOCKA_INCLUDE_DIR})
    target_link_libraries(test_sitl_${t} PRIVATE quadwind_sitl ${QWS_CMOCKA_LIBRARY} m)
    add_test(NAME sitl_${t} COMMAND test_sitl_${t})
    set_tests_properties(sitl_${t} PROPERTIES TIMEOUT ${QW_T120} LABELS sitl)
  endforeach()
endif()

# the parsers' fuzz harness: the corpus replayed always; libFuzzer with -DQUADWIND_FUZZ=ON
add_executable(fuzz_sitl_replay ${PROJECT_SOURCE_DIR}/tests/fuzz/replay.c fuzz_sitl.c)
target_link_libraries(fuzz_sitl_replay PRIVATE quadwind_sitl)
file(GLOB QWS_FUZZ_INPUTS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/*)
add_test(NAME sitl_fuzz_replay COMMAND fuzz_sitl_replay ${QWS_FUZZ_INPUTS})
set_tests_properties(sitl_fuzz_replay PROPERTIES LABELS sitl)
if(QUADWIND_FUZZ)
  add_executable(fuzz_sitl fuzz_sitl.c)
  target_compile_options(fuzz_sitl PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_sitl PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_sitl PRIVATE quadwind_sitl)
endif()

# the command without a peer: options, keys, messages, the motor map of every vehicle
foreach(t usage port_in_use keys vehicles files)
  add_test(NAME sitl_cli_${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sitl_cli_test.sh ${t}
           $<TARGET_FILE:quadwind> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work_cli_${t})
  set_tests_properties(sitl_cli_${t} PROPERTIES TIMEOUT ${QW_T60} LABELS sitl)
endforeach()

find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(WARNING "tests/sitl: python3 not found; the peers' tests are not registered")
  return()
endif()
# the peers: PX4's protocol ...
foreach(t frames boot hover second_peer loopback silent disconnect garbage bad_crc truncated
          unknown_id bad_values)
  add_test(NAME sitl_px4_${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_px4.py
                   $<TARGET_FILE:quadwind> ${CMAKE_CURRENT_BINARY_DIR}/work_px4_${t} ${t})
  set_tests_properties(sitl_px4_${t} PROPERTIES TIMEOUT ${QW_T120} LABELS sitl)
endforeach()
# an independent MAVLink implementation as PX4 (node-mavlink from npm; skipped without it)
add_test(NAME sitl_px4_node_mavlink
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_px4.py
                 $<TARGET_FILE:quadwind> ${CMAKE_CURRENT_BINARY_DIR}/work_px4_node node_mavlink)
set_tests_properties(sitl_px4_node_mavlink PROPERTIES TIMEOUT ${QW_T120} LABELS sitl SKIP_RETURN_CODE 77)
# ... and ArduPilot's
foreach(t frames reset missed lost bad_magic bad_length garbage bad_values second_peer silent
          loopback hover winds)
  add_test(NAME sitl_ardupilot_${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_ardupilot.py
                   $<TARGET_FILE:quadwind> ${CMAKE_CURRENT_BINARY_DIR}/work_ap_${t} ${t})
  set_tests_properties(sitl_ardupilot_${t} PROPERTIES TIMEOUT ${QW_T120} LABELS sitl)
endforeach()
