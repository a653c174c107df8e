# tiltwin-score: scenarios through the plant, the twin's engine and the monitor's core in
# one process, scored against the plant's truth. tiltwin_score is the library campaigns use.
add_library(tiltwin_score STATIC tws_score.c)
target_include_directories(tiltwin_score PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tiltwin_score PUBLIC tiltwin_plant tiltwin_twin_engine tiltwin_monitor_core m)

add_executable(tiltwin-score main.c)
target_link_libraries(tiltwin-score PRIVATE tiltwin_score tiltwin_base PkgConfig::CJSON)
install(TARGETS tiltwin-score RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
