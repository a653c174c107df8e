# tests/kin: chassis loader, POE kinematics, ground and contacts, mass
# properties, contact estimation.
foreach(t chassis poe ground mass estimate)
  tiltwin_unit_test(test_kin_${t} test_kin_${t}.c tiltwin_model)
  target_compile_definitions(test_kin_${t} PRIVATE TILTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
