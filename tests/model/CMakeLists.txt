# tests/model: support polygon, margins, tilt dynamics, prediction,
# and tiltwin-calc through a shell script.
foreach(t support margins tilt predict touch turn sunops bounce rk)
  tiltwin_unit_test(test_model_${t} test_model_${t}.c tiltwin_model)
  target_compile_definitions(test_model_${t} PRIVATE TILTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
add_test(NAME test_model_calc
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_model_calc.sh $<TARGET_FILE:tiltwin-calc>
                 ${PROJECT_SOURCE_DIR})
