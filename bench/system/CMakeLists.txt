# bench/system: the fleet benchmark of the real twin and monitor over DDS
# (tw_loadgen replays recorded plant states; bench_system.sh drives it all,
# tw_benchreport prints the table of medians, tw_fsync_probe times an
# isolated fsync where the alert log lives, tw_nulltwin is the twin's DDS
# path without its engine).
add_executable(tw_loadgen tw_loadgen.c lg_ids.c lg_record.c lg_send.c lg_stats.c)
target_link_libraries(tw_loadgen PRIVATE tiltwin_wire CycloneDDS::ddsc PkgConfig::CJSON m)
add_executable(tw_nulltwin tw_nulltwin.c)
target_link_libraries(tw_nulltwin PRIVATE tiltwin_twin_fleet tiltwin_twin_engine)
add_executable(tw_benchreport tw_benchreport.c lg_stats.c)
target_link_libraries(tw_benchreport PRIVATE tiltwin_base PkgConfig::CJSON m)
add_executable(tw_fsync_probe tw_fsync_probe.c lg_stats.c)
target_link_libraries(tw_fsync_probe PRIVATE tiltwin_base m)
add_executable(tw_engine_replay tw_engine_replay.c lg_record.c lg_stats.c)
target_link_libraries(tw_engine_replay PRIVATE tiltwin_twin_engine PkgConfig::CJSON m)

# tw_loadgen's fleet ids: every id once, a gateway's vehicles in one bucket.
add_executable(test_lg_ids test_lg_ids.c lg_ids.c)
target_link_libraries(test_lg_ids PRIVATE tiltwin_wire PkgConfig::CMOCKA)
add_test(NAME test_lg_ids COMMAND test_lg_ids)

# tw_benchreport's "kept up" on made-up fleet runs (no DDS, no timing).
add_test(NAME bench_kept_up
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_kept_up.sh $<TARGET_FILE:tw_benchreport> ${CMAKE_CURRENT_BINARY_DIR}/kept_up)
