#!/bin/sh
# DDS test: the twin dies and comes back. A plant process (states) and a twin
# process (estimates) feed the real tiltwin-monitor; SIGKILL the twin: every
# vehicle goes STALE_TWIN within the liveliness lease (and no STALE_PLANT);
# restart it: the alerts clear with their own ids.
# usage: test_mon_twin.sh MONITOR TESTPUB DOMAIN WORKDIR
set -u
MON=$1 PUB=$2 DOM=$3 WORK=$4
PIDS=""
rm -rf "$WORK" && mkdir -p "$WORK" || exit 1
cleanup() {
  for p in $PIDS; do kill -KILL "$p" 2>/dev/null; done
}
trap cleanup EXIT
trap 'exit 1' INT TERM
fail() {
  echo "FAIL: $*"
  for f in "$WORK"/*.out "$WORK"/*.err; do [ -f "$f" ] && { echo "--- $f"; cat "$f"; }; done
  exit 1
}
count() { # lines of $1 matching all patterns $2..
  f=$1; shift
  out=$(cat "$f" 2>/dev/null)
  for pat in "$@"; do out=$(printf '%s\n' "$out" | grep -e "$pat"); done
  printf '%s\n' "$out" | grep -c .
}
# Waits up to $1 s until file $3 has $2 lines matching all patterns $4..
wait_n() {
  t=$1 n=$2; shift 2
  i=0
  while [ "$i" -lt $((t * 100)) ]; do
    [ "$(count "$@")" -ge "$n" ] && return 0
    sleep 0.01
    i=$((i + 1))
  done
  return 1
}
ms() { echo $(($(date +%s%N) / 1000000)); }

# Stale limits of 0.5 s: a loaded CI machine can stall a publisher for more
# than the 0.1 / 0.2 s deadlines; the lease bound below still holds.
"$MON" --domain "$DOM" --log "$WORK/alerts.jsonl" --json --no-view --stale-plant 0.5 --stale-twin 0.5 \
  >"$WORK/mon.out" 2>"$WORK/mon.err" &
M=$!; PIDS="$PIDS $M"
PUBARGS="--domain $DOM --vehicles 3 --tip-vehicle 0 --pause-vehicle 0"
"$PUB" $PUBARGS --duration 9 --topics state >"$WORK/plant.out" 2>&1 &
P=$!; PIDS="$PIDS $P"
"$PUB" $PUBARGS --duration 9 --topics estimate >"$WORK/twin1.out" 2>&1 &
T=$!; PIDS="$PIDS $T"
sleep 2
[ "$(grep -c . "$WORK/mon.out")" -eq 0 ] || fail "alerts while plant and twin run normally"

T0=$(ms)
kill -KILL "$T"; wait "$T" 2>/dev/null
wait_n 3 3 "$WORK/mon.out" '"kind":"STALE_TWIN"' '"state":"RAISED"' || fail "not every vehicle went STALE_TWIN"
DT=$(($(ms) - T0))
echo "twin killed: STALE_TWIN for 3 vehicles after $DT ms (stale limit 500 ms, liveliness lease 1000 ms)"
[ "$DT" -le 1500 ] || fail "STALE_TWIN took $DT ms, beyond the 1 s lease"
[ "$(count "$WORK/mon.out" '"kind":"STALE_PLANT"')" -eq 0 ] || fail "STALE_PLANT although the plant runs"

T1=$(ms)
"$PUB" $PUBARGS --duration 3 --topics estimate >"$WORK/twin2.out" 2>&1 &
T=$!; PIDS="$PIDS $T"
wait_n 5 3 "$WORK/mon.out" '"kind":"STALE_TWIN"' '"state":"CLEARED"' || fail "STALE_TWIN not cleared after the restart"
echo "twin restarted: STALE_TWIN cleared for 3 vehicles after $(($(ms) - T1)) ms (process start and discovery included)"
for v in 1 2 3; do
  R=$(grep "\"vehicle_id\":$v," "$WORK/mon.out" | grep RAISED | sed 's/.*"alert_id":\([0-9]*\),.*/\1/')
  C=$(grep "\"vehicle_id\":$v," "$WORK/mon.out" | grep CLEARED | sed 's/.*"alert_id":\([0-9]*\),.*/\1/')
  [ -n "$R" ] && [ "$R" = "$C" ] || fail "vehicle $v: raise id '$R', clear id '$C'"
done
[ "$(grep -c . "$WORK/mon.out")" -eq 6 ] || fail "expected exactly 3 raises and 3 clears"
kill -TERM "$M"; wait "$M" || fail "monitor exit status $? after SIGTERM"
echo "PASS"
