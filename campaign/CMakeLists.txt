# quadwind_campaign: campaign files, the executor (POSIX threads; MPI ranks in
# exec_mpi.c with -DQUADWIND_MPI=ON, one rank in exec_local.c otherwise), the
# statistics and the results folder of `quadwind sweep` (docs/campaigns.md).
add_library(quadwind_campaign STATIC
  parse.c parse_axis.c exec.c output.c stats.c results.c)
target_include_directories(quadwind_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadwind_campaign PUBLIC quadwind_io Threads::Threads m)
if(QUADWIND_MPI)
  target_sources(quadwind_campaign PRIVATE exec_mpi.c)
  target_link_libraries(quadwind_campaign PUBLIC MPI::MPI_C)
  message(STATUS "quadwind sweep: MPI on (MPI ${MPI_C_VERSION})")
else()
  target_sources(quadwind_campaign PRIVATE exec_local.c)
endif()
