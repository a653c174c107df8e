# tests/plant: the ODE plant (issue 4). Scenarios from config/scenarios/;
# bad files in bad/, fault cases in data/.
set(SCEN ${PROJECT_SOURCE_DIR}/config/scenarios)

tiltwin_unit_test(test_plant_soft test_plant_soft.c tiltwin_plant)

add_executable(test_plant_rest test_plant_rest.c)
target_link_libraries(test_plant_rest PRIVATE tiltwin_plant PkgConfig::CMOCKA)
add_test(NAME test_plant_rest COMMAND test_plant_rest ${SCEN}/idle_flat.json)

add_executable(test_plant_tilt test_plant_tilt.c)
target_link_libraries(test_plant_tilt PRIVATE tiltwin_plant)
add_test(NAME test_plant_tilt COMMAND test_plant_tilt ${SCEN}/tilt_table.json)

add_executable(test_plant_paper test_plant_paper.c)
target_link_libraries(test_plant_paper PRIVATE tiltwin_plant)
add_test(NAME test_plant_paper COMMAND test_plant_paper ${SCEN})
