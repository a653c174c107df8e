# tests/browser/: the live view in Debian's chromium (headless, puppeteer-core
# from npm at the committed lockfile); the system test's environment and lib.sh.
tiltwin_next_domain(browser_domain)
add_test(NAME browser_live_view COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_live_view.sh)
set_tests_properties(browser_live_view PROPERTIES TIMEOUT 120 LABELS "system;browser" ENVIRONMENT
  "SYS_DOMAIN=${browser_domain};SYS_SRC=${PROJECT_SOURCE_DIR};SYS_WORK=${CMAKE_CURRENT_BINARY_DIR}/live_view;SYS_PLANT=$<TARGET_FILE:tiltwin-plant>;SYS_TWIN=$<TARGET_FILE:tiltwin-twin>;SYS_MON=$<TARGET_FILE:tiltwin-monitor>;SYS_REC=$<TARGET_FILE:sys_rec>;SYS_GARBAGE=$<TARGET_FILE:sys_garbage>;SYS_CHECK=$<TARGET_FILE:sys_check>;SYS_DUMP=$<TARGET_FILE:mon_alertdump>")
