# Unit, property and multi-process tests. Every test that touches DDS gets
# its own domain id from tiltwin_next_domain(), so ctest -j never cross-talks.
set(TILTWIN_DOMAIN_COUNTER 10 CACHE INTERNAL "")
function(tiltwin_next_domain out)
  math(EXPR next "${TILTWIN_DOMAIN_COUNTER} + 1")
  set(TILTWIN_DOMAIN_COUNTER ${next} CACHE INTERNAL "")
  set(${out} ${TILTWIN_DOMAIN_COUNTER} PARENT_SCOPE)
endfunction()

# A cmocka unit test from one source file, linked with the given libraries.
function(tiltwin_unit_test name src)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ${ARGN} PkgConfig::CMOCKA)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/lib)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

# One folder per area; each owns its CMakeLists.txt. fuzz (libFuzzer) only in a fuzz build.
set(areas lib base http wire kin model twin plant dds monitor system security install service browser reproduce cli score topic campaign)
if(TILTWIN_FUZZ)
  list(APPEND areas fuzz)
endif()
foreach(area ${areas})
  add_subdirectory(${area})
endforeach()
