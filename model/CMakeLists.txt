# tiltwin_model: the pure analytic model (no DDS, no ODE): chassis parameters,
# screw-theory kinematics, support and tilt axis, margins, tilting dynamics.
file(GLOB TWM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(tiltwin_model STATIC ${TWM_SOURCES})
target_include_directories(tiltwin_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tiltwin_model PUBLIC tiltwin_base SUNDIALS::cvode SUNDIALS::nvecserial PkgConfig::CJSON m)
