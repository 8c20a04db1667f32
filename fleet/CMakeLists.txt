# quadwind_fleet: many flights on threads, batched where their models can share the
# batched step (include/quadwind/fleet.h): the one executor of the campaigns and of the
# Python package. The core and POSIX threads only.
add_library(quadwind_fleet STATIC flight.c stream.c lockstep.c)
target_link_libraries(quadwind_fleet PUBLIC quadwind_static Threads::Threads)
set_target_properties(quadwind_fleet PROPERTIES POSITION_INDEPENDENT_CODE ON)
install(TARGETS quadwind_fleet ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# fat LTO objects, as the core's (cmake/install.cmake): the installed archive links with any
# C compiler
get_target_property(qw_fleet_ipo quadwind_fleet INTERPROCEDURAL_OPTIMIZATION)
if(qw_fleet_ipo AND CMAKE_C_COMPILER_ID STREQUAL "GNU")
  target_compile_options(quadwind_fleet PRIVATE -ffat-lto-objects)
endif()
