# tiltwin-campaign: fault-injection campaigns over tiltwin_score (inproc mode), on forked
# workers, or through the real plant, twin and monitor over DDS (dds mode: twc_world, twc_proc,
# twc_dscore). tiltwin_campaign holds everything but main.c, for the tests.
add_library(tiltwin_campaign STATIC twc_spec.c twc_gen.c twc_score.c twc_runner.c twc_report.c twc_figures.c
            twc_report_dds.c twc_proc.c twc_world.c twc_dscore.c)
target_include_directories(tiltwin_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tiltwin_campaign PUBLIC tiltwin_score tiltwin_reproduce tiltwin_plant tiltwin_base
                      PkgConfig::CJSON m)

add_executable(tiltwin-campaign main.c)
target_link_libraries(tiltwin-campaign PRIVATE tiltwin_campaign)
# dds mode runs these: found beside the campaign once installed, here in the build tree (twb_data_program)
target_compile_definitions(tiltwin-campaign PRIVATE TWC_BUILT_PLANT="$<TARGET_FILE:tiltwin-plant>"
                           TWC_BUILT_TWIN="$<TARGET_FILE:tiltwin-twin>" TWC_BUILT_MONITOR="$<TARGET_FILE:tiltwin-monitor>"
                           TWC_BUILT_TOPIC="$<TARGET_FILE:tiltwin-topic>")
add_dependencies(tiltwin-campaign tiltwin-plant tiltwin-twin tiltwin-monitor tiltwin-topic)
install(TARGETS tiltwin-campaign RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
