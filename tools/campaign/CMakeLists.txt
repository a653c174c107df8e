# tiltwin-campaign: fault-injection campaigns over tiltwin_score (inproc mode), on forked
# workers. tiltwin_campaign holds everything but main.c, for the tests.
add_library(tiltwin_campaign STATIC twc_spec.c twc_gen.c twc_score.c twc_runner.c twc_report.c twc_figures.c)
target_include_directories(tiltwin_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tiltwin_campaign PUBLIC tiltwin_score tiltwin_reproduce tiltwin_plant tiltwin_base
                      PkgConfig::CJSON m)

add_executable(tiltwin-campaign main.c)
target_link_libraries(tiltwin-campaign PRIVATE tiltwin_campaign)
install(TARGETS tiltwin-campaign RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
