# base/: what every other folder shares and nothing in it depends on: the
# math and units header, the one error space, the quantity reader of input
# files, the command-line helpers, where the shipped data is (twb_data),
# systemd's service protocol (twb_service, libsystemd's sd_notify).
add_library(tiltwin_base STATIC twb_error.c twb_cli.c twb_quantity.c twb_data.c twb_service.c)
target_include_directories(tiltwin_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tiltwin_base PUBLIC PkgConfig::CJSON PkgConfig::SYSTEMD m)
target_compile_definitions(tiltwin_base PRIVATE TILTWIN_VERSION="${PROJECT_VERSION}")
# twb_data: a program inside this build tree reads the source's config/; an
# installed one never does (it uses PREFIX/share/tiltwin).
set_source_files_properties(twb_data.c PROPERTIES COMPILE_DEFINITIONS TILTWIN_BUILD_DIR="${CMAKE_BINARY_DIR}")
