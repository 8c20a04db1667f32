# The fleet (include/quadwind/fleet.h) against each run flown alone (cmocka).
find_path(CMOCKA_INCLUDE_DIR NAMES cmocka.h)
find_library(CMOCKA_LIBRARY NAMES cmocka)
add_executable(test_fleet test_fleet.c)
target_include_directories(test_fleet PRIVATE ${CMOCKA_INCLUDE_DIR})
target_link_libraries(test_fleet PRIVATE quadwind_fleet ${CMOCKA_LIBRARY} m)
add_test(NAME fleet COMMAND test_fleet)
set_tests_properties(fleet PROPERTIES TIMEOUT ${QW_T120} LABELS "fleet;threads")
