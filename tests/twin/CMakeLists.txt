tiltwin_unit_test(test_twin_engine test_twin_engine.c tiltwin_twin_engine)
tiltwin_unit_test(test_twin_ground test_twin_ground.c tiltwin_twin_engine)
tiltwin_unit_test(test_twin_rates test_twin_rates.c tiltwin_twin_engine)
tiltwin_unit_test(test_attitude test_attitude.c tiltwin_model)
add_test(NAME test_twin_args COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_twin_args.sh $<TARGET_FILE:tiltwin-twin>)
tiltwin_next_domain(twin_wb_domain)
add_test(NAME test_twin_write_batch
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_twin_write_batch.sh $<TARGET_FILE:tiltwin-twin> ${twin_wb_domain}
                 ${CMAKE_CURRENT_BINARY_DIR}/write_batch)
set_tests_properties(test_twin_write_batch PROPERTIES TIMEOUT 30)
