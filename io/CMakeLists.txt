# quadwind_io: scenario files in and out (libconfig), one flight and its output
# folder, JSON through jansson, the CSV reader, and the one home of the tool side's
# shared helpers (qwio_util.h); wind fields from NetCDF files (libnetcdf) and CSV series
# (field_netcdf.c, field_series.c; docs/wind-fields.md).
# Public headers: include/quadwind/io.h and include/quadwind/field_io.h, installed with
# the core's headers; qwio_util.h is for the layers above in this tree (campaign, plot,
# the tool) and not installed.
find_path(LIBCONFIG_INCLUDE_DIR libconfig.h)
find_library(LIBCONFIG_LIBRARY NAMES config)
if(NOT LIBCONFIG_INCLUDE_DIR OR NOT LIBCONFIG_LIBRARY)
  message(FATAL_ERROR "libconfig not found: apt-get install libconfig-dev")
endif()
find_path(JANSSON_INCLUDE_DIR jansson.h)
find_library(JANSSON_LIBRARY NAMES jansson)
if(NOT JANSSON_INCLUDE_DIR OR NOT JANSSON_LIBRARY)
  message(FATAL_ERROR "jansson not found: apt-get install libjansson-dev")
endif()

find_path(NETCDF_INCLUDE_DIR netcdf.h)
find_library(NETCDF_LIBRARY NAMES netcdf)
if(NOT NETCDF_INCLUDE_DIR OR NOT NETCDF_LIBRARY)
  message(FATAL_ERROR "libnetcdf not found: apt-get install libnetcdf-dev")
endif()

add_library(quadwind_io STATIC
  scenario.c scenario_write.c run.c files.c json.c csv.c util.c wind_series.c
  field_netcdf.c field_series.c field_attach.c)
# this folder for "qwio_util.h" (in-tree users only; <quadwind/io.h> is the core's include/)
target_include_directories(quadwind_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  ${LIBCONFIG_INCLUDE_DIR} ${JANSSON_INCLUDE_DIR})
# field_attach.c's lock over the fields read (wind.field.file)
find_package(Threads REQUIRED)
target_link_libraries(quadwind_io PUBLIC quadwind_static ${LIBCONFIG_LIBRARY} ${JANSSON_LIBRARY} Threads::Threads m)
# netcdf.h is the field readers' own (field_io.h does not include it); an archive's
# PRIVATE library still goes on its users' link lines
target_include_directories(quadwind_io PRIVATE ${NETCDF_INCLUDE_DIR})
target_link_libraries(quadwind_io PRIVATE ${NETCDF_LIBRARY})
set_target_properties(quadwind_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

install(TARGETS quadwind_io ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
