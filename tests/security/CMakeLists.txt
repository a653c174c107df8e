# tests/security/: DDS Security (scripts/pki.sh, --security) between simulated
# hosts (network namespaces; root, else skipped with 77), and the PKI script
# and option's refusals (no root needed). Each test has its own domain id.
set(SEC_DIR ${CMAKE_CURRENT_SOURCE_DIR})
# tiltwin_security_test(name script timeout): the driver gets every program by environment.
function(tiltwin_security_test name script timeout)
  tiltwin_next_domain(dom)
  add_test(NAME ${name} COMMAND sh ${SEC_DIR}/${script})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} SKIP_RETURN_CODE 77 LABELS "security;dds" ENVIRONMENT
    "SEC_DOMAIN=${dom};SEC_SRC=${PROJECT_SOURCE_DIR};SEC_PLANT=$<TARGET_FILE:tiltwin-plant>;SEC_TWIN=$<TARGET_FILE:tiltwin-twin>;SEC_MON=$<TARGET_FILE:tiltwin-monitor>;SEC_PROBE=$<TARGET_FILE:tw_probe>;SEC_CMDR=$<TARGET_FILE:plant_sub>;SEC_CHECK=$<TARGET_FILE:sys_check>;SEC_DUMP=$<TARGET_FILE:mon_alertdump>")
endfunction()

tiltwin_security_test(security_fleet_netns fleet_netns.sh 120)
tiltwin_security_test(security_intruders_netns intruders_netns.sh 120)
tiltwin_security_test(security_pki pki.sh 60)
