# Run at install time (install(SCRIPT)): fills the units and the example
# environment file with the prefix given then (cmake --install --prefix, or
# make install PREFIX=...), so the units name the programs where they land.
# TILTWIN_SYSTEMD_SRC is set by the install(CODE) before this script.
set(TILTWIN_BIN ${CMAKE_INSTALL_PREFIX}/bin)
set(TILTWIN_DATA ${CMAKE_INSTALL_PREFIX}/share/tiltwin)
set(TILTWIN_DOC ${CMAKE_INSTALL_PREFIX}/share/doc/tiltwin)
set(units $ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/lib/systemd/system)
foreach(role plant twin monitor)
  message(STATUS "Installing: ${units}/tiltwin-${role}@.service")
  configure_file(${TILTWIN_SYSTEMD_SRC}/tiltwin-${role}@.service.in ${units}/tiltwin-${role}@.service @ONLY)
endforeach()
set(env $ENV{DESTDIR}${TILTWIN_DATA}/systemd/tiltwin.env.example)
message(STATUS "Installing: ${env}")
configure_file(${TILTWIN_SYSTEMD_SRC}/tiltwin.env.in ${env} @ONLY)
