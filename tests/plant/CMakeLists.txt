# tests/plant: the ODE plant. Scenarios from config/scenarios/;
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

add_executable(test_plant_faults test_plant_faults.c)
target_link_libraries(test_plant_faults PRIVATE tiltwin_plant)
add_test(NAME test_plant_faults COMMAND test_plant_faults ${CMAKE_CURRENT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR})

add_test(NAME test_plant_determinism
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/determinism.sh $<TARGET_FILE:tiltwin-plant>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/determinism.json ${CMAKE_CURRENT_BINARY_DIR})

add_test(NAME test_plant_bad_files
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bad_files.sh $<TARGET_FILE:tiltwin-plant> ${CMAKE_CURRENT_SOURCE_DIR}/bad)

add_executable(plant_sub plant_sub.c)
target_link_libraries(plant_sub PRIVATE tiltwin_wire)
tiltwin_next_domain(plant_dom)
add_test(NAME test_plant_dds
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/dds_smoke.sh $<TARGET_FILE:tiltwin-plant> $<TARGET_FILE:plant_sub>
                 ${plant_dom} ${SCEN}/idle_flat.json)
set_tests_properties(test_plant_dds PROPERTIES TIMEOUT 60 LABELS dds)

add_executable(test_plant_steer test_plant_steer.c)
target_link_libraries(test_plant_steer PRIVATE tiltwin_plant)
add_test(NAME test_plant_steer COMMAND test_plant_steer ${SCEN}/slope_tipover.json ${CMAKE_CURRENT_SOURCE_DIR}/data/slope_no_steer.json)

add_executable(test_plant_drive test_plant_drive.c)
target_link_libraries(test_plant_drive PRIVATE tiltwin_plant)
add_test(NAME test_plant_drive COMMAND test_plant_drive ${CMAKE_CURRENT_SOURCE_DIR}/data)

add_executable(test_plant_speculative test_plant_speculative.c)
target_link_libraries(test_plant_speculative PRIVATE tiltwin_plant)
set(SPEC_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
add_test(NAME test_plant_speculative
         COMMAND test_plant_speculative
                 ${SCEN}/paper_obstacle.json ${SPEC_DATA}/paper_obstacle_bounded.json
                 ${SCEN}/tilt_table.json ${SPEC_DATA}/tilt_table_bounded.json
                 ${SCEN}/slope_tipover.json ${SPEC_DATA}/slope_tipover_bounded.json
                 ${SCEN}/rough_ground.json ${SPEC_DATA}/rough_ground_bounded.json
                 ${SCEN}/paper_obstacle_adams.json ${SPEC_DATA}/paper_obstacle_adams_bounded.json
                 ${SPEC_DATA}/fiala_side_slope.json ${SPEC_DATA}/fiala_side_slope_bounded.json)

add_executable(test_plant_steer_geometry test_plant_steer_geometry.c)
target_link_libraries(test_plant_steer_geometry PRIVATE tiltwin_plant)
add_test(NAME test_plant_steer_geometry COMMAND test_plant_steer_geometry ${SCEN}/idle_flat.json)
add_executable(test_plant_tyre test_plant_tyre.c)
target_link_libraries(test_plant_tyre PRIVATE tiltwin_plant)
target_compile_definitions(test_plant_tyre PRIVATE PROJECT_CHASSIS="${PROJECT_SOURCE_DIR}/config/chassis/ecolog570d.json")
add_test(NAME test_plant_tyre COMMAND test_plant_tyre ${SCEN} ${CMAKE_CURRENT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR})
