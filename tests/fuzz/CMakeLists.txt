# tests/fuzz/: libFuzzer targets (TILTWIN_FUZZ, clang; the whole tree is built
# with coverage, ASan and UBSan): samples off the wire, chassis and scenario
# files, the monitor's alert log, tiltwin-calc's JSON, campaign specs. Each is a ctest test
# (label fuzz) that fuzzes for FUZZ_SECONDS (default 3) from its seed corpus
# corpus/NAME/ (docs/fuzzing.md); the target tiltwin_fuzz builds them all.
add_custom_target(tiltwin_fuzz)
set(FUZZ_SRC ${CMAKE_CURRENT_SOURCE_DIR})

# tiltwin_fuzz_target(NAME SOURCE LIBRARIES...): the executable fuzz_NAME and its test.
function(tiltwin_fuzz_target name src)
  add_executable(fuzz_${name} ${src})
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(tiltwin_fuzz fuzz_${name})
  tiltwin_next_domain(dom)
  add_test(NAME fuzz_${name} COMMAND sh ${FUZZ_SRC}/run.sh $<TARGET_FILE:fuzz_${name}> ${name}
           ${FUZZ_SRC}/corpus/${name} ${CMAKE_CURRENT_BINARY_DIR}/${name})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz ENVIRONMENT "TILTWIN_DOMAIN=${dom}")
endfunction()

tiltwin_fuzz_target(wire_state fuzz_wire.c tiltwin_wire CycloneDDS::ddsc)
tiltwin_fuzz_target(wire_estimate fuzz_wire.c tiltwin_wire CycloneDDS::ddsc)
target_compile_definitions(fuzz_wire_estimate PRIVATE FUZZ_WIRE_ESTIMATE)
# Cyclone's internal headers (serdata, sertype) use the GNU asm keyword.
set_target_properties(fuzz_wire_state fuzz_wire_estimate PROPERTIES C_EXTENSIONS ON)
tiltwin_fuzz_target(chassis fuzz_chassis.c tiltwin_model)
tiltwin_fuzz_target(scenario fuzz_scenario.c tiltwin_plant)
tiltwin_fuzz_target(log fuzz_log.c tiltwin_monitor_core)
tiltwin_fuzz_target(calc fuzz_calc.c tiltwin_model tiltwin_base PkgConfig::CJSON m)
tiltwin_fuzz_target(campaign fuzz_campaign.c tiltwin_campaign)
# tiltwin-topic's decoder of recorded samples, compiled from its source (a program, not a library).
tiltwin_fuzz_target(topic fuzz_topic.c tiltwin_wire CycloneDDS::ddsc)
target_sources(fuzz_topic PRIVATE ${PROJECT_SOURCE_DIR}/tools/topic/twtp_cdr.c)
target_include_directories(fuzz_topic PRIVATE ${PROJECT_SOURCE_DIR}/tools/topic)
set_target_properties(fuzz_topic PROPERTIES C_EXTENSIONS ON)
target_include_directories(fuzz_calc PRIVATE ${PROJECT_SOURCE_DIR}/tools/calc)
