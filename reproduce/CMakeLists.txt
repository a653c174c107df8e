# reproduce/: tiltwin-reproduce, the source paper's nine situations with the
# ODE plant (for the paper's ADAMS) beside the twin's model (docs/reproduction.md).
# The library holds the parts with a public trp_ API (tested alone); the
# program's parts share trp_internal.h.
add_library(tiltwin_reproduce STATIC trp_excursion.c trp_model.c trp_plot.c)
target_include_directories(tiltwin_reproduce PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tiltwin_reproduce PUBLIC tiltwin_model tiltwin_twin_engine tiltwin_wire m)

add_executable(tiltwin-reproduce main.c trp_paper.c trp_rows.c trp_plant_run.c trp_side_run.c trp_engine_run.c
               trp_command.c trp_analysis.c trp_table.c trp_markdown.c trp_json.c trp_runs.c trp_figures.c
               trp_output.c trp_calibrate.c trp_bounce_run.c)
target_link_libraries(tiltwin-reproduce PRIVATE tiltwin_reproduce tiltwin_plant tiltwin_twin_engine tiltwin_base
                      PkgConfig::CJSON)
install(TARGETS tiltwin-reproduce RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
