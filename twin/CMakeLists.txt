# twin/: the analytic model library (model/, pure C, no DDS, no ODE), the
# calculator over it (calc/) and the real-time twin process (twin/).
add_subdirectory(model)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/calc/CMakeLists.txt)
  add_subdirectory(calc)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/twin/CMakeLists.txt)
  add_subdirectory(twin)
endif()
