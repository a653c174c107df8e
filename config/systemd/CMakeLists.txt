# config/systemd/: the service units (templated per instance) and the example
# environment file; their paths are filled in at install time, with the
# prefix the installation uses (install_units.cmake).
install(CODE "set(TILTWIN_SYSTEMD_SRC \"${CMAKE_CURRENT_SOURCE_DIR}\")")
install(SCRIPT install_units.cmake)
