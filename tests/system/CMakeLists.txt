# tests/system/: end-to-end tests of tiltwin-plant + tiltwin-twin + tiltwin-monitor
# over DDS. Each test is a shell driver (sourcing lib.sh) with its own
# domain id; helper programs record, publish garbage and check the logs.
add_executable(sys_rec sys_rec.c)
target_link_libraries(sys_rec PRIVATE tiltwin_monitor_core tiltwin_wire CycloneDDS::ddsc PkgConfig::CJSON)
add_executable(sys_garbage sys_garbage.c sys_bad.c)
target_link_libraries(sys_garbage PRIVATE tiltwin_wire CycloneDDS::ddsc PkgConfig::CJSON m)
add_executable(sys_check sys_check.c sys_compare.c sys_jlines.c)
target_link_libraries(sys_check PRIVATE tiltwin_monitor_core PkgConfig::CJSON m)

# A TwinEstimate reader and writer of the contract before the trajectory's
# traj_* sequences (v1/): its types only, so Cyclone alone, not tiltwin_wire.
idlc_generate(TARGET sys_v1_idl FILES v1/tiltwin_v1.idl WARNINGS no-implicit-extensibility)
add_executable(sys_v1 sys_v1.c)
target_link_libraries(sys_v1 PRIVATE sys_v1_idl CycloneDDS::ddsc m)

set(SYS_DIR ${CMAKE_CURRENT_SOURCE_DIR})
# tiltwin_system_test(name script timeout [args...]): the driver gets every program by environment.
function(tiltwin_system_test name script timeout)
  tiltwin_next_domain(dom)
  add_test(NAME ${name} COMMAND sh ${SYS_DIR}/${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} LABELS system ENVIRONMENT
    "SYS_DOMAIN=${dom};SYS_SRC=${PROJECT_SOURCE_DIR};SYS_WORK=${CMAKE_CURRENT_BINARY_DIR}/${name};SYS_PLANT=$<TARGET_FILE:tiltwin-plant>;SYS_TWIN=$<TARGET_FILE:tiltwin-twin>;SYS_MON=$<TARGET_FILE:tiltwin-monitor>;SYS_REC=$<TARGET_FILE:sys_rec>;SYS_GARBAGE=$<TARGET_FILE:sys_garbage>;SYS_CHECK=$<TARGET_FILE:sys_check>;SYS_DUMP=$<TARGET_FILE:mon_alertdump>")
endfunction()

tiltwin_system_test(system_tipover test_tipover.sh 60)
# Today's twin and monitor beside a reader and a writer of the contract before the traj_* sequences.
tiltwin_system_test(system_versions test_versions.sh 60 $<TARGET_FILE:sys_v1> $<TARGET_FILE:tiltwin-topic>)
tiltwin_system_test(system_prometheus test_prometheus.sh 90)
tiltwin_system_test(system_http_bad test_http_bad.sh 90)
tiltwin_system_test(system_http_api test_http_api.sh 90)
tiltwin_system_test(system_nominal_idle test_nominal.sh 60 idle_flat)
tiltwin_system_test(system_nominal_drive test_nominal.sh 60 drive_flat)
tiltwin_system_test(system_recovers_obstacle test_nominal.sh 60 paper_obstacle TIP_IMMINENT)
tiltwin_system_test(system_plant_leaves test_plant_leaves.sh 60)
tiltwin_system_test(system_fleet_threads test_fleet_threads.sh 90)
# the monitor sharded as the twins are: each knows its shard's vehicles alone.
tiltwin_system_test(system_monitor_shards test_monitor_shards.sh 90)
# bench/system's tw_nulltwin (the twin's DDS path alone) answers tw_loadgen's 10 vehicles; the monitor accepts its estimates.
tiltwin_system_test(system_nulltwin test_nulltwin.sh 30 $<TARGET_FILE:tw_nulltwin> $<TARGET_FILE:tw_loadgen>)
# Faults: the alert expected and its detection delay (s after the onset,
# data time). At least the monitor's hold for that alert (div-time 0.5 s,
# warn-hold 0.1 s): none can come sooner. At most the delay measured
# (README.md: 1.29, 1.67, 0.54, 0.42 s) plus half again, rounded up to 0.5 s.
tiltwin_system_test(system_fault_payload_shift test_fault.sh 60 fault_payload_shift DIVERGENCE 0.5 2.0)
tiltwin_system_test(system_fault_gyro_bias test_fault.sh 60 fault_gyro_bias DIVERGENCE 0.5 2.5)
tiltwin_system_test(system_fault_leg_collapse test_fault.sh 60 fault_leg_collapse TIP_WARNING 0.1 1.0)
tiltwin_system_test(system_fault_tyre_loss test_fault.sh 60 fault_tyre_loss TIP_WARNING 0.1 1.0)
tiltwin_system_test(system_kill_restart test_kill.sh 90)
tiltwin_system_test(system_garbage test_garbage.sh 60)
tiltwin_system_test(system_validate_idle_flat test_validate.sh 90 idle_flat)
tiltwin_system_test(system_validate_paper_obstacle test_validate.sh 90 paper_obstacle)
tiltwin_system_test(system_validate_paper_other_lift test_validate.sh 90 paper_other_lift)
tiltwin_system_test(system_validate_paper_other_shorten test_validate.sh 90 paper_other_shorten)
tiltwin_system_test(system_validate_paper_steer_away test_validate.sh 90 paper_steer_away)
tiltwin_system_test(system_validate_paper_steer_toward test_validate.sh 90 paper_steer_toward)
tiltwin_system_test(system_validate_paper_tilt_lift test_validate.sh 90 paper_tilt_lift)
tiltwin_system_test(system_validate_paper_tilt_shorten test_validate.sh 90 paper_tilt_shorten)
# Rough ground: the twin assumes the plane of the loaded wheel centres under
# every tyre; the height field (8 cm RMS, 3 m wavelength) tilts each contact's own normal.
# Slope: as the machine rolls over its downhill pair the estimate lags the
# wheels leaving the ground (README.md says why these tolerances).
tiltwin_system_test(system_validate_rough_ground test_validate.sh 90 rough_ground 0.15 0.08 0.10 0.70)
tiltwin_system_test(system_validate_slope_tipover test_validate.sh 90 slope_tipover 0.15 0.05 0.15 0.70)
tiltwin_system_test(system_validate_tilt_table test_validate.sh 150 tilt_table)
# Fleets: two twin shards and a hot standby on three hosts (network namespaces; root, else it skips).
tiltwin_system_test(system_fleet_netns test_fleet_netns.sh 90)
set_tests_properties(system_fleet_netns PROPERTIES SKIP_RETURN_CODE 77)
# One worker thread of the primary hung (ptrace; skips where that is not permitted): its vehicles fail over alone.
tiltwin_system_test(system_fleet_hang test_fleet_hang.sh 60 $<TARGET_FILE:tw_threadstop> $<TARGET_FILE:notify_listen>)
set_tests_properties(system_fleet_hang PROPERTIES SKIP_RETURN_CODE 77)
