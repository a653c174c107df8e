# tests/reproduce/: the excursion analysis against hand-worked histories,
# a quick run of tiltwin-reproduce whose JSON is checked for sanity, and its
# command line (help, version, bad options).
tiltwin_unit_test(test_repro_excursion test_repro_excursion.c tiltwin_reproduce)
tiltwin_unit_test(test_repro_model test_repro_model.c tiltwin_reproduce)

add_executable(check_reproduce check_reproduce.c)
target_link_libraries(check_reproduce PRIVATE PkgConfig::CJSON m)

add_test(NAME test_reproduce_run
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_reproduce.sh $<TARGET_FILE:tiltwin-reproduce>
                 $<TARGET_FILE:check_reproduce> ${PROJECT_SOURCE_DIR}/config/scenarios
                 ${CMAKE_CURRENT_BINARY_DIR}/run)
set_tests_properties(test_reproduce_run PROPERTIES TIMEOUT 120)

add_test(NAME test_reproduce_cli
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_reproduce_cli.sh $<TARGET_FILE:tiltwin-reproduce> ${PROJECT_VERSION}
                 ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(test_reproduce_cli PROPERTIES TIMEOUT 30)
