# quadwind_campaign: campaign files, the executor (POSIX threads; MPI ranks in
# exec_mpi.c with -DQUADWIND_MPI=ON, one rank in exec_local.c otherwise), the
# statistics and the results folder of `quadwind sweep` (docs/campaigns.md);
# runs.h5 with HDF5 (h5out.c, h5journal.c) where it is found, h5out_none.c
# otherwise. HDF5 is linked here only: the core needs libm alone.
add_library(quadwind_campaign STATIC
  parse.c parse_axis.c exec.c output.c fmt17.c stats.c results.c)
# the public header only (include/quadwind/campaign.h); the internal ones are this folder's
target_include_directories(quadwind_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadwind_campaign PUBLIC quadwind_io quadwind_fleet Threads::Threads m)
if(QUADWIND_MPI)
  target_sources(quadwind_campaign PRIVATE exec_mpi.c)
  target_link_libraries(quadwind_campaign PUBLIC MPI::MPI_C)
  message(STATUS "quadwind sweep: MPI on (MPI ${MPI_C_VERSION})")
else()
  target_sources(quadwind_campaign PRIVATE exec_local.c)
endif()
option(QUADWIND_HDF5 "quadwind sweep --format hdf5 (runs.h5) where HDF5 is found" ON)
if(QUADWIND_HDF5)
  find_package(HDF5 COMPONENTS C QUIET)
endif()
if(QUADWIND_HDF5 AND HDF5_FOUND)
  target_sources(quadwind_campaign PRIVATE h5out.c h5journal.c)
  target_include_directories(quadwind_campaign SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
  target_compile_definitions(quadwind_campaign PRIVATE ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
  target_link_libraries(quadwind_campaign PUBLIC ${HDF5_C_LIBRARIES})
  message(STATUS "quadwind sweep: HDF5 on (HDF5 ${HDF5_VERSION}; --format hdf5)")
  set_property(GLOBAL PROPERTY QW_HDF5 ON)
else()
  target_sources(quadwind_campaign PRIVATE h5out_none.c)
  message(STATUS "quadwind sweep: HDF5 not found (Debian: apt-get install libhdf5-dev): no --format hdf5")
  set_property(GLOBAL PROPERTY QW_HDF5 OFF)
endif()
