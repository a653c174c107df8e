tiltwin_unit_test(test_twin_engine test_twin_engine.c tiltwin_twin_engine)
tiltwin_unit_test(test_attitude test_attitude.c tiltwin_model)
add_test(NAME test_twin_args COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_twin_args.sh $<TARGET_FILE:tiltwin-twin>)
