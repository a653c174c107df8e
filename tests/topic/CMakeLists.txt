# tiltwin-topic: record, info, export and play against the real plant, twin
# and monitor over DDS (separate processes), sqlite3 and jq from Debian. Each
# test has its own domain id and a discovery tag unique to its run.
# tp_xtypes: a reader without the generated header (type discovery); it
# links tiltwin_wire only for the shared DDS options (tw_dds).
add_executable(tp_xtypes tp_xtypes.c)
target_link_libraries(tp_xtypes PRIVATE tiltwin_wire tiltwin_base CycloneDDS::ddsc)
# Cyclone's XTypes headers use the GNU asm keyword.
set_target_properties(tp_xtypes PROPERTIES C_EXTENSIONS ON)

set(TOPIC_DIR ${CMAKE_CURRENT_SOURCE_DIR})
function(tiltwin_topic_test name script timeout)
  tiltwin_next_domain(dom)
  add_test(NAME ${name} COMMAND sh ${TOPIC_DIR}/${script})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} SKIP_RETURN_CODE 77 LABELS "topic;dds" ENVIRONMENT
    "TP_DOMAIN=${dom};TP_SRC=${PROJECT_SOURCE_DIR};TP_WORK=${CMAKE_CURRENT_BINARY_DIR}/${name};TP_TOPIC=$<TARGET_FILE:tiltwin-topic>;TP_PLANT=$<TARGET_FILE:tiltwin-plant>;TP_TWIN=$<TARGET_FILE:tiltwin-twin>;TP_MON=$<TARGET_FILE:tiltwin-monitor>;TP_PROBE=$<TARGET_FILE:tw_probe>;TP_XTYPES=$<TARGET_FILE:tp_xtypes>")
endfunction()

tiltwin_topic_test(topic_fleet test_fleet.sh 90)
tiltwin_topic_test(topic_kill test_kill.sh 60)
tiltwin_topic_test(topic_bad test_bad.sh 60)
tiltwin_topic_test(topic_xtypes test_xtypes.sh 60)
tiltwin_topic_test(topic_rcvbuf test_rcvbuf.sh 60)
