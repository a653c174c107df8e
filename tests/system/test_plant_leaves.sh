#!/bin/sh
# System test: a vehicle that ends its run leaves the fleet cleanly: the
# monitor sees its instance disposed (the alerts of a vehicle that left are
# cleared as "vehicle left the fleet"), not a lost plant: no STALE_PLANT and
# no STALE_TWIN at the end. Repeated three times, since a lost dispose is a
# race. Uses idle_flat cut to 1 s.
. "$(dirname "$0")/lib.sh"

start_twin_monitor
for i in 1 2 3; do
  run_plant "leave$i" "$SCEN/idle_flat.json" --duration 1
  sleep 0.6
done
stop_twin_monitor
N=$(count_alerts "$WORK/mon.out" --state RAISED)
[ "$N" -eq 0 ] || fail "$N alerts raised when the plant ended its runs (a lost dispose?): $(cut -c1-200 "$WORK/mon.out")"
echo "PASS: three runs ended without a STALE alert"
