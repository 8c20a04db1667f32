# Installing libquadwind for embedders: the libraries and headers, a
# relocatable quadwind.pc (pkg-config) and a CMake package (find_package).
# Included from the top-level CMakeLists.txt once quadwind_obj,
# quadwind_static and quadwind_shared are defined.
#
#   find_package(quadwind 0.1 REQUIRED)
#   target_link_libraries(app PRIVATE quadwind::quadwind)         # shared
#   target_link_libraries(app PRIVATE quadwind::quadwind_static)  # static
#
# Another library joins the same package with one line, e.g.
#   install(TARGETS quadwind_io EXPORT quadwindTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
#           LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# plus qw_exported_includes(quadwind_io) and, for a short name, the EXPORT_NAME
# property (quadwind::io); its dependencies on quadwind_static or
# quadwind_shared then resolve inside the export set.

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The installed libquadwind.a must link with any C compiler. GCC's LTO objects
# are slim (bytecode only) by default: clang, or gcc -fno-lto, finds no code in
# them. Fat objects carry machine code beside the bytecode, so the tool, the
# benchmark and the shared library still link with LTO, unchanged. Compilers
# without fat LTO objects here (clang 14) build the core without LTO. An
# embedder linking with -flto under another GCC version may meet a bytecode
# version error; -fno-lto then links the machine code.
get_target_property(qw_obj_ipo quadwind_obj INTERPROCEDURAL_OPTIMIZATION)
if(qw_obj_ipo)
  if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
    target_compile_options(quadwind_obj PRIVATE -ffat-lto-objects)
  else()
    set_target_properties(quadwind_obj PROPERTIES INTERPROCEDURAL_OPTIMIZATION OFF)
  endif()
endif()

# Header search path of an exported target: the source tree when built here,
# the installed include directory after installation.
function(qw_exported_includes target)
  set_property(TARGET ${target} PROPERTY INTERFACE_INCLUDE_DIRECTORIES
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endfunction()
qw_exported_includes(quadwind_static)
qw_exported_includes(quadwind_shared)

# quadwind::quadwind is the shared library (what most users want: the name of
# the package), quadwind::quadwind_static the archive; the same names work in a
# build that adds this tree with add_subdirectory().
set_target_properties(quadwind_shared PROPERTIES EXPORT_NAME quadwind)
set_target_properties(quadwind_static PROPERTIES EXPORT_NAME quadwind_static)
add_library(quadwind::quadwind ALIAS quadwind_shared)
add_library(quadwind::quadwind_static ALIAS quadwind_static)

install(TARGETS quadwind_static quadwind_shared EXPORT quadwindTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/quadwind DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# CMake package: targets, config, version. 0.x promises no compatibility
# between minor versions, so a request for 0.1 accepts 0.1.z only.
set(QW_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/quadwind)
install(EXPORT quadwindTargets NAMESPACE quadwind:: DESTINATION ${QW_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/quadwindConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/quadwindConfig.cmake INSTALL_DESTINATION ${QW_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/quadwindConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/quadwindConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/quadwindConfigVersion.cmake DESTINATION ${QW_CMAKE_DIR})

# pkg-config: the prefix is found from the .pc file's own place (${pcfiledir}),
# so the installed tree is right under any --prefix or DESTDIR and after it is
# moved. Absolute libdir or includedir settings are kept as given (an absolute
# libdir places the .pc file outside the prefix: the prefix is then fixed).
set(QW_PC_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(QW_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH qw_pc_up /qw/${QW_PC_DIR} /qw)
  string(REGEX REPLACE "/$" "" qw_pc_up "${qw_pc_up}")
  set(QW_PC_PREFIX "\${pcfiledir}/${qw_pc_up}")
endif()
foreach(d LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${d}}")
    set(QW_PC_${d} "${CMAKE_INSTALL_${d}}")
  else()
    set(QW_PC_${d} "\${prefix}/${CMAKE_INSTALL_${d}}")
  endif()
endforeach()
configure_file(${CMAKE_CURRENT_LIST_DIR}/quadwind.pc.in ${CMAKE_CURRENT_BINARY_DIR}/quadwind.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/quadwind.pc DESTINATION ${QW_PC_DIR})
