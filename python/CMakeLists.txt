# quadwind._core, the Python package's extension (docs/python.md): the binding code of
# python/src over the libraries the quadwind program links (the core, io, the fleet), built
# with the project's flags. python/setup.py configures a build with -DQUADWIND_PYTHON=ON for
# the Python that runs it and builds this target alone.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
Python3_add_library(quadwind_python MODULE WITH_SOABI
  src/module.c src/common.c src/model.c src/summary.c src/sim.c src/batch.c src/wind.c)
set_target_properties(quadwind_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/quadwind)
target_link_libraries(quadwind_python PRIVATE quadwind_fleet quadwind_io Python3::NumPy)
# the module exports PyInit__core alone: the libraries' functions stay inside it, so the link
# calls them directly (no PLT) as the program's link does
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/core.map "{ global: PyInit__core; local: *; };\n")
target_link_options(quadwind_python PRIVATE -Wl,--version-script=${CMAKE_CURRENT_BINARY_DIR}/core.map)
