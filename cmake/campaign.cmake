# Campaigns: `quadwind sweep` (tools/cli/sweep.c, tools/cli/campaign_*.c) on
# POSIX threads, optionally across MPI ranks; the campaign benchmark.
# Included from the top-level CMakeLists.txt after quadwind_cli, quadwind and
# quadwind-bench are defined.

option(QUADWIND_MPI "quadwind sweep across MPI ranks (mpirun -np K quadwind sweep FILE)" OFF)

find_package(Threads REQUIRED)

target_sources(quadwind_cli PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/../tools/cli/sweep.c
  ${CMAKE_CURRENT_LIST_DIR}/../tools/cli/campaign_parse.c
  ${CMAKE_CURRENT_LIST_DIR}/../tools/cli/campaign_output.c
  ${CMAKE_CURRENT_LIST_DIR}/../tools/cli/campaign_stats.c
  ${CMAKE_CURRENT_LIST_DIR}/../tools/cli/campaign_exec.c)
target_link_libraries(quadwind_cli PUBLIC Threads::Threads m)

if(QUADWIND_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  target_link_libraries(quadwind_cli PUBLIC MPI::MPI_C)
  target_compile_definitions(quadwind_cli PRIVATE QUADWIND_MPI=1)
  message(STATUS "quadwind sweep: MPI on (MPI ${MPI_C_VERSION})")
endif()

# quadwind-bench --campaign: campaign throughput on 1 and on all cores
target_sources(quadwind-bench PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../bench/bench_campaign.c)
target_link_libraries(quadwind-bench PRIVATE quadwind_cli Threads::Threads)
