# tiltwin-calc: command-line calculator over the analytic model (margins,
# tilt prediction, a chassis file's default stance), JSON in and out.
add_executable(tiltwin-calc main.c)
target_link_libraries(tiltwin-calc PRIVATE tiltwin_model tiltwin_base PkgConfig::CJSON m)
install(TARGETS tiltwin-calc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
