# tiltwin-topic: record, info, export and play against the real plant, twin
# and monitor over DDS (separate processes), sqlite3 and jq from Debian. Each
# test has its own domain id and a discovery tag unique to its run.
set(TOPIC_DIR ${CMAKE_CURRENT_SOURCE_DIR})
function(tiltwin_topic_test name script timeout)
  tiltwin_next_domain(dom)
  add_test(NAME ${name} COMMAND sh ${TOPIC_DIR}/${script})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} LABELS "topic;dds" ENVIRONMENT
    "TP_DOMAIN=${dom};TP_SRC=${PROJECT_SOURCE_DIR};TP_WORK=${CMAKE_CURRENT_BINARY_DIR}/${name};TP_TOPIC=$<TARGET_FILE:tiltwin-topic>;TP_PLANT=$<TARGET_FILE:tiltwin-plant>;TP_TWIN=$<TARGET_FILE:tiltwin-twin>;TP_MON=$<TARGET_FILE:tiltwin-monitor>;TP_PROBE=$<TARGET_FILE:tw_probe>")
endfunction()

tiltwin_topic_test(topic_fleet test_fleet.sh 90)
tiltwin_topic_test(topic_kill test_kill.sh 60)
tiltwin_topic_test(topic_bad test_bad.sh 60)
