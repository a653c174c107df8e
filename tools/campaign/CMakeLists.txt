# tiltwin-campaign: fault-injection campaigns over tiltwin_score (inproc mode), on forked workers.
add_executable(tiltwin-campaign main.c twc_spec.c twc_gen.c twc_score.c twc_runner.c twc_report.c twc_figures.c)
target_link_libraries(tiltwin-campaign PRIVATE tiltwin_score tiltwin_reproduce tiltwin_plant tiltwin_base
                      PkgConfig::CJSON m)
install(TARGETS tiltwin-campaign RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
