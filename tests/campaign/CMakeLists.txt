# Campaign tests: `quadwind sweep` run as a user runs it (campaign_test.sh), and
# the aggregation unit-tested on synthetic data (cmocka).

find_path(CMOCKA_INCLUDE_DIR NAMES cmocka.h)
find_library(CMOCKA_LIBRARY NAMES cmocka)
if(NOT CMOCKA_INCLUDE_DIR OR NOT CMOCKA_LIBRARY)
  message(FATAL_ERROR "cmocka not found (Debian: apt-get install libcmocka-dev)")
endif()

add_executable(test_campaign_stats test_campaign_stats.c)
target_include_directories(test_campaign_stats PRIVATE ${CMOCKA_INCLUDE_DIR})
target_link_libraries(test_campaign_stats PRIVATE quadwind_campaign ${CMOCKA_LIBRARY} m)
add_test(NAME campaign_stats COMMAND test_campaign_stats)
set_tests_properties(campaign_stats PROPERTIES TIMEOUT ${QW_T60} LABELS campaign)

if(QUADWIND_MPI)
  set(QW_CAMPAIGN_MPI ON)
  set(QW_CAMPAIGN_MPIEXEC ${MPIEXEC_EXECUTABLE})
else()
  set(QW_CAMPAIGN_MPI OFF)
  set(QW_CAMPAIGN_MPIEXEC mpirun)
endif()

get_property(QW_CAMPAIGN_HDF5 GLOBAL PROPERTY QW_HDF5)
if(NOT QW_CAMPAIGN_HDF5)
  set(QW_CAMPAIGN_HDF5 OFF)
endif()
foreach(t threads mpi resume layouts resume_h5 full nohdf5 diverge div_codes bad_input progress
          examples)
  add_test(NAME campaign_${t}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_test.sh ${t}
            $<TARGET_FILE:quadwind> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work_${t}
            ${QW_CAMPAIGN_MPI} ${QW_CAMPAIGN_MPIEXEC} ${QW_CAMPAIGN_HDF5})
  set_tests_properties(campaign_${t} PROPERTIES TIMEOUT ${QW_T120} SKIP_RETURN_CODE 77 LABELS campaign)
endforeach()
# about 7 s in Release, a minute under ThreadSanitizer (scripts/hardening.sh tsan)
set_tests_properties(campaign_resume campaign_mpi campaign_layouts campaign_resume_h5
                     PROPERTIES TIMEOUT ${QW_T300})

# the lane width forced to each path (tests/campaign/lanes_test.sh)
add_test(NAME campaign_lanes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lanes_test.sh $<TARGET_FILE:quadwind> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work_lanes)
set_tests_properties(campaign_lanes PROPERTIES TIMEOUT ${QW_T120} LABELS campaign)
