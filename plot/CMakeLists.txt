# quadwind_plot: the figures of run and study folders (figures.c: generated
# gnuplot scripts, gnuplot run as a program; campaign_figs.c: campaign folders)
# and the report (report.c).
# docs/figures.md; the tests are in tests/plot.
add_library(quadwind_plot STATIC figures.c campaign_figs.c report.c)
# the public headers only (include/quadwind/plot.h, viewer.h); plot_internal.h is this folder's
target_include_directories(quadwind_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadwind_plot PUBLIC quadwind_io m)
include(${CMAKE_CURRENT_SOURCE_DIR}/viewer.cmake)  # the interactive viewer (viewer.c)
