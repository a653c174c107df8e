# tests/cli/: every program's command line keeps the convention (--help,
# --version, one-line errors with status 2). One argument per program:
#   "PATH|ARGS|OPTION|BAD ARGS|BAD ARGS..."
# ARGS (may be empty) precede every check (a sub-command: then a missing or
# unknown one is checked too); OPTION needs a value (empty: the program has
# none); each BAD ARGS is an option with a malformed value.
set(cli_programs
  "$<TARGET_FILE:tiltwin-plant>|run|--log|--fleet 1.5|--rate fast|--domain x"
  "$<TARGET_FILE:tiltwin-twin>||--chassis|--points abc|--threads 1.5|--domain x|--http 99999|--http 1.2.3:80|--shard 2/2|--shard 1|--warmup -1"
  "$<TARGET_FILE:tiltwin-monitor>||--log|--monitor-id 1.5|--div-angle abc|--domain x|--http 99999|--http host:80"
  "$<TARGET_FILE:tiltwin-calc>|margins|"
  "$<TARGET_FILE:tiltwin-reproduce>||--out"
  "$<TARGET_FILE:tiltwin-score>||--duration|--seed 1.5|--duration abc"
  "$<TARGET_FILE:tiltwin-campaign>||--out|--jobs 1.5|--jobs 0|--mode fast")
add_test(NAME test_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh ${PROJECT_VERSION} ${cli_programs})
set_tests_properties(test_cli PROPERTIES TIMEOUT 120)
