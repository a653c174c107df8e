# tiltwin-twin: the real-time twin process. twt_engine is the pipeline
# (no DDS calls; tested and benchmarked alone), main.c the DDS glue.
add_library(tiltwin_twin_engine STATIC twt_engine.c twt_predict.c twt_bounce.c)
target_include_directories(tiltwin_twin_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tiltwin_twin_engine PUBLIC tiltwin_model tiltwin_wire)

# tiltwin_twin_fleet: the twin's DDS endpoints as a member of a fleet (its
# ChassisState reader, its estimate writers and their liveliness, the
# warm-up gate, the watch over the other twins); a library so that
# bench/system's tw_nulltwin measures the same DDS path without the engine.
add_library(tiltwin_twin_fleet STATIC twf_fleet.c)
target_include_directories(tiltwin_twin_fleet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tiltwin_twin_fleet PUBLIC tiltwin_wire)

find_package(Threads REQUIRED)
add_executable(tiltwin-twin main.c)
target_link_libraries(tiltwin-twin PRIVATE tiltwin_twin_engine tiltwin_twin_fleet Threads::Threads)
install(TARGETS tiltwin-twin RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# tiltwin_twin_http: the twin's /metrics over tiltwin_http.
add_library(tiltwin_twin_http STATIC twt_http.c)
target_include_directories(tiltwin_twin_http PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tiltwin_twin_http PUBLIC tiltwin_twin_engine tiltwin_http)
target_link_libraries(tiltwin-twin PRIVATE tiltwin_twin_http)
