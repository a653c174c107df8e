# bench/kin: per-sample kinematics cost (wheel centres, bodies, contact estimation).
add_executable(bench_kin bench_kin.c)
target_link_libraries(bench_kin PRIVATE tiltwin_model)
