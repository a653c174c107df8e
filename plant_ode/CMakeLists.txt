# plant_ode/: the ODE multibody plant. tiltwin_plant (simulation, ground,
# scenarios, faults, log, DDS I/O) and the thin executable tiltwin-plant.
add_library(tiltwin_plant STATIC
  twp_soft.c twp_rng.c twp_ode.c twp_scenario.c twp_ground.c
  twp_scenario_ground.c twp_scenario_events.c
  twp_vehicle.c twp_body.c twp_actuator.c twp_contact.c twp_tyre.c twp_solve.c twp_sense.c twp_episode.c
  twp_fault.c twp_log.c twp_dds.c twp_run.c)
target_include_directories(tiltwin_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tiltwin_plant PUBLIC tiltwin_model tiltwin_wire PkgConfig::ODE PkgConfig::CJSON m)

add_executable(tiltwin-plant main.c)
target_link_libraries(tiltwin-plant PRIVATE tiltwin_plant)
install(TARGETS tiltwin-plant RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
