# base/: what every other folder shares and nothing in it depends on: the
# math and units header, the one error space, the quantity reader of input
# files, the command-line helpers.
add_library(tiltwin_base STATIC twb_error.c twb_cli.c twb_quantity.c)
target_include_directories(tiltwin_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tiltwin_base PUBLIC PkgConfig::CJSON m)
target_compile_definitions(tiltwin_base PRIVATE TILTWIN_VERSION="${PROJECT_VERSION}")
