# lib.sh: shared by the tiltwin-topic test drivers: the programs (from the
# environment ctest sets), a fresh work dir, a DDS tag unique to this run,
# and a trap that stops every process the test started (tests/lib/proc.sh).
set -u
. "$(dirname "$0")/../lib/proc.sh"
for v in TP_DOMAIN TP_SRC TP_WORK TP_TOPIC TP_PLANT TP_TWIN TP_MON TP_PROBE; do
  eval "[ -n \"\${$v:-}\" ]" || { echo "lib.sh: $v is not set (run through ctest)" >&2; exit 2; }
done
for tool in sqlite3 jq; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool is missing (Debian package $tool)"; exit 1; }
done
WORK=$TP_WORK
DEMO=$TP_SRC/config/scenarios/demo
TOPIC=$TP_TOPIC
rm -rf "$WORK" && mkdir -p "$WORK" || exit 2
DDS="--domain $TP_DOMAIN --dds-tag tiltwin-topic-$$-$(date +%s%N)"
trap 'proc_cleanup' EXIT
trap 'exit 1' INT TERM HUP

# start NAME CMD...: proc_start with stdout/stderr in $WORK/NAME.out and .err.
start() {
  _name=$1
  shift
  proc_start "$@" >"$WORK/$_name.out" 2>"$WORK/$_name.err"
}

# fail MESSAGE: says it with the tails of the outputs, exits 1.
fail() {
  echo "FAIL: $*"
  for f in "$WORK"/*.err; do
    [ -s "$f" ] && { echo "--- $f"; tail -n 8 "$f"; }
  done
  exit 1
}

# fleet NAME SECONDS: the demo fleet (vehicles 1..3, docs/topic.md) in real
# time for SECONDS, logging to $WORK/NAME.plant.jsonl; waits for its end.
fleet() {
  start "$1.plant" "$TP_PLANT" run "$DEMO/obstacle.json" "$DEMO/slope.json" "$DEMO/idle.json" --realtime \
    --duration "$2" --log "$WORK/$1.plant.jsonl" $DDS
  proc_wait "$PROC_LAST" 60 || fail "the plant failed (status $?)"
}

# plant_states LOG VEHICLE [FROM_NS [TO_NS]]: ChassisState lines the plant
# logged for VEHICLE with FROM_NS <= t_ns <= TO_NS.
plant_states() {
  jq -c --argjson v "$2" --argjson a "${3:-0}" --argjson b "${4:-9223372036854775807}" \
    'select(.type == "state" and .vehicle == $v and .t_ns >= $a and .t_ns <= $b)' "$1" | wc -l
}

# sql FILE QUERY: sqlite3's answer, one row a line.
sql() {
  sqlite3 -batch -noheader "$1" "$2"
}
