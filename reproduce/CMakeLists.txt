# reproduce/: tiltwin-reproduce, the source paper's nine situations with the
# ODE plant (for the paper's ADAMS) beside the twin's model (docs/reproduction.md).
add_library(tiltwin_reproduce STATIC trp_excursion.c trp_model.c trp_plot.c)
target_include_directories(tiltwin_reproduce PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tiltwin_reproduce PUBLIC tiltwin_model tiltwin_twin_engine tiltwin_wire m)

add_executable(tiltwin-reproduce main.c)
target_link_libraries(tiltwin-reproduce PRIVATE tiltwin_reproduce tiltwin_plant tiltwin_twin_engine
                      PkgConfig::CJSON)
install(TARGETS tiltwin-reproduce RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
