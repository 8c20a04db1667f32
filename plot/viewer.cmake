# The viewer (plot/viewer.c): its scripts and styles embedded at build time, so the
# tool needs no installed share folder. Included from the top-level CMakeLists.txt
# after quadwind_plot is defined.
set(QWP_VIEWER_ASSETS
  uplot_js=${CMAKE_CURRENT_LIST_DIR}/vendor/uPlot.iife.min.js
  uplot_css=${CMAKE_CURRENT_LIST_DIR}/vendor/uPlot.min.css
  viewer_css=${CMAKE_CURRENT_LIST_DIR}/viewer/viewer.css
  common_js=${CMAKE_CURRENT_LIST_DIR}/viewer/common.js
  run_js=${CMAKE_CURRENT_LIST_DIR}/viewer/run.js
  campaign_js=${CMAKE_CURRENT_LIST_DIR}/viewer/campaign.js)
set(qwp_files "")
foreach(pair IN LISTS QWP_VIEWER_ASSETS)
  string(REGEX REPLACE "^[^=]*=" "" f "${pair}")
  list(APPEND qwp_files "${f}")
endforeach()
set(QWP_GEN ${CMAKE_CURRENT_BINARY_DIR}/plot_gen)
file(MAKE_DIRECTORY ${QWP_GEN})
add_custom_command(
  OUTPUT ${QWP_GEN}/viewer_assets.c ${QWP_GEN}/viewer_assets.h
  COMMAND ${CMAKE_COMMAND} -DOUT_DIR=${QWP_GEN} "-DASSETS=${QWP_VIEWER_ASSETS}"
          -P ${CMAKE_CURRENT_LIST_DIR}/embed.cmake
  DEPENDS ${qwp_files} ${CMAKE_CURRENT_LIST_DIR}/embed.cmake
  COMMENT "Embedding the viewer's scripts and styles"
  VERBATIM)
target_sources(quadwind_plot PRIVATE ${CMAKE_CURRENT_LIST_DIR}/viewer.c ${QWP_GEN}/viewer_assets.c)
target_include_directories(quadwind_plot PRIVATE ${QWP_GEN})
