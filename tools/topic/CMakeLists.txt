# tiltwin-topic: list, echo, hz, record, play, info and export the tiltwin
# topics (docs/topic.md); recordings are SQLite files (Debian's libsqlite3).
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
add_executable(tiltwin-topic main.c twtp_topic.c twtp_cdr.c twtp_print.c twtp_bag.c twtp_record.c twtp_play.c
                             twtp_info.c twtp_echo.c twtp_hz.c twtp_list.c)
target_link_libraries(tiltwin-topic PRIVATE tiltwin_wire tiltwin_base CycloneDDS::ddsc PkgConfig::SQLITE3 m)
install(TARGETS tiltwin-topic RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Cyclone's serdata and CDR stream headers use the GNU asm keyword.
set_target_properties(tiltwin-topic PROPERTIES C_EXTENSIONS ON)
