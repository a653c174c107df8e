# lib.sh: shared helpers of the system test drivers: the programs (from the
# environment ctest sets, see CMakeLists.txt), a fresh work dir, a DDS tag
# unique to this run, start with named outputs, bounded waits, and a trap that
# kills every process the test started on every exit path (process bookkeeping
# from tests/lib/proc.sh: proc_wait/proc_stop/proc_kill...).
set -u
. "$(dirname "$0")/../lib/proc.sh"
for v in SYS_DOMAIN SYS_SRC SYS_WORK SYS_PLANT SYS_TWIN SYS_MON SYS_REC SYS_GARBAGE SYS_CHECK SYS_DUMP; do
  eval "[ -n \"\${$v:-}\" ]" || { echo "lib.sh: $v is not set (run through ctest)" >&2; exit 2; }
done
WORK=$SYS_WORK
SCEN=$SYS_SRC/config/scenarios
MY_SCEN=$SYS_SRC/tests/system/scenarios
rm -rf "$WORK" && mkdir -p "$WORK" || exit 2
# The domain id alone does not isolate a run (other build trees number their
# domains the same way); a discovery tag unique to this run does.
DDS="--domain $SYS_DOMAIN --dds-tag tiltwin-sys-$$-$(date +%s%N)"

trap 'proc_cleanup' EXIT
trap 'exit 1' INT TERM HUP

# sys_start NAME CMD...: proc_start CMD with stdout/stderr into
# $WORK/NAME.out and .err; its pid in PROC_LAST.
sys_start() {
  name=$1
  shift
  proc_start "$@" >"$WORK/$name.out" 2>"$WORK/$name.err"
}

now_ns() { date +%s%N; }

# fail MESSAGE: prints it and the tails of the run's outputs, exits 1.
fail() {
  echo "FAIL: $*"
  for f in "$WORK"/*.err "$WORK"/*.out; do
    [ -s "$f" ] && { echo "--- $f (last 15 lines)"; tail -n 15 "$f"; }
  done
  exit 1
}

# count_alerts FILE [sys_check alerts filters]: number of matching alert events.
count_alerts() {
  "$SYS_CHECK" alerts "$@" | cut -d' ' -f1
}

# has_alert FILE [filters]: true when at least one alert event matches.
has_alert() {
  [ "$(count_alerts "$@")" -ge 1 ]
}

# start_twin_monitor [MONITOR ARGS...]: recorder ($WORK/rec.jsonl, with
# $SYS_REC_ARGS), monitor (with --json) and twin (with $SYS_TWIN_ARGS), then a
# pause for discovery. Pids in REC_PID, MON_PID, TWIN_PID.
start_twin_monitor() {
  sys_start rec "$SYS_REC" $DDS --out "$WORK/rec.jsonl" ${SYS_REC_ARGS:-}
  REC_PID=$PROC_LAST
  sys_start mon "$SYS_MON" $DDS --json --no-view --log "$WORK/alerts.jsonl" "$@"
  MON_PID=$PROC_LAST
  sys_start twin "$SYS_TWIN" $DDS ${SYS_TWIN_ARGS:-}
  TWIN_PID=$PROC_LAST
  wait_until 5 grep -q "alert ids continue" "$WORK/mon.err" || fail "monitor did not start"
  sleep 0.5
}

# stop_twin_monitor: stops what start_twin_monitor started (SIGTERM, bounded
# waits); fails the test when the monitor or the twin does not exit with 0.
stop_twin_monitor() {
  proc_stop "$MON_PID" || fail "monitor exit status $?"
  proc_stop "$TWIN_PID" || fail "twin exit status $?"
  proc_stop "$REC_PID"
}

# run_plant NAME SCENARIO [PLANT ARGS...]: runs the plant in real time to its
# end (at most 90 s), logging to $WORK/NAME.plant.jsonl.
run_plant() {
  name=$1
  scen=$2
  shift 2
  sys_start "$name.plant" "$SYS_PLANT" run "$scen" $DDS --realtime --log "$WORK/$name.plant.jsonl" "$@"
  proc_wait "$PROC_LAST" 90 || fail "plant on $scen failed (status $?)"
}

# get_counter VAR FILE KEY [SUBKEY]: the twin's counter KEY (SUBKEY of
# object KEY) from the last counter line in FILE into VAR; fails the test
# when the line lacks it.
get_counter() {
  _gc_var=$1
  shift
  _gc_val=$("$SYS_CHECK" counter "$@") || fail "the twin's counter $2${3:+ $3} is missing from $1"
  eval "$_gc_var=\$_gc_val"
}

# get_mon_rejected VAR FILE REASON: the monitor's count of states rejected
# for REASON, from the last summary in FILE (its stderr), into VAR; fails
# the test when the summary does not list the reason.
get_mon_rejected() {
  _gm_val=$(grep '^  states: .* rejected' "$2" | tail -n 1 | tr ' ,' '\n\n' | sed -n "s/^$3=\([0-9]*\)\$/\1/p")
  [ -n "$_gm_val" ] || fail "the monitor's summary in $2 lists no '$3' rejections"
  eval "$1=\$_gm_val"
}

# get_mon_est_rejected VAR FILE REASON: the monitor's count of estimates
# rejected for REASON, from the last summary in FILE, into VAR; fails the test
# when the summary does not list the reason.
get_mon_est_rejected() {
  _gm_val=$(grep '^  estimates: .* rejected' "$2" | tail -n 1 | tr ' ,' '\n\n' | sed -n "s/^$3=\([0-9]*\)\$/\1/p")
  [ -n "$_gm_val" ] || fail "the monitor's summary in $2 lists no '$3' estimate rejections"
  eval "$1=\$_gm_val"
}

# get_mon_estimates_rejected VAR FILE: the monitor's count of rejected
# estimates, from the last summary in FILE, into VAR; fails without one.
get_mon_estimates_rejected() {
  _gm_val=$(grep '^  estimates: ' "$2" | tail -n 1 | sed -n 's/.*accepted, \([0-9]*\) rejected.*/\1/p')
  [ -n "$_gm_val" ] || fail "no monitor summary with the estimates rejected in $2"
  eval "$1=\$_gm_val"
}

# The lead time a TIP_IMMINENT must have before the CoM crosses the tilt
# axis (s, data time; sys_check lead). At least LEAD_MIN_S: two thirds of
# the least measured (0.29 s, README.md), an alert much later is too late to
# act on. At most LEAD_MAX_S, the monitor's tip horizon (--tip-horizon, 2 s):
# an alert raised longer before than the horizon it predicts over was raised
# for something else and not cleared.
LEAD_MIN_S=0.2
LEAD_MAX_S=2.0

# ge A B: true when the number A >= B.
ge() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a >= b) }'; }

# check_stale ALERTS UNTIL: a STALE alert raised up to data time UNTIL (s) is
# only accepted when the recording shows the data really stopped that long
# (on a loaded machine a process can stall); fails otherwise.
check_stale() {
  for kind in STALE_PLANT:state:0.09 STALE_TWIN:estimate:0.18; do
    k=${kind%%:*}
    rest=${kind#*:}
    n=$(count_alerts "$1" --kind "$k" --state RAISED --until "$2")
    [ "$n" -eq 0 ] && continue
    gap=$("$SYS_CHECK" gap "$WORK/rec.jsonl" "${rest%%:*}" 1)
    ge "$gap" "${rest#*:}" || fail "$n $k alerts although no ${rest%%:*} was more than $gap s late"
    echo "note: $n $k alerts, and ${rest%%:*} samples did stop for $gap s (a stalled process on a loaded machine)"
  done
}
