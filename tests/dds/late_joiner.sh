# late_joiner.sh: a reader that joins after 1000 alerts were written (the
# writer still alive) receives all 1000, each exactly once and intact
# (transient-local with a keep-all durability service).
. "$(dirname "$0")/lib.sh"
proc_start "$PROBE" pub alert --domain "$DOM" --seed 23 --count 1000 --period-ms 0 --wait-match 0 \
  --ready-file "$TW_TMP/written"
pub=$PROC_LAST
tw_wait_file "$TW_TMP/written" 20 "$pub" || exit 1
proc_start "$PROBE" sub alert --domain "$DOM" --seed 23 --count 1000 --exact --timeout-ms 20000
proc_wait "$PROC_LAST" 30 || { echo "FAIL: late joiner did not get all 1000 alerts"; exit 1; }
proc_stop "$pub" || { echo "FAIL: alert publisher failed"; exit 1; }
