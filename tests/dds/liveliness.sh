# liveliness.sh: a writer process killed with SIGKILL (the reader kills it and
# starts the clock) is reported by liveliness_changed (not alive) about one
# liveliness lease later. Accepted: 0.8 to 1.5 leases.
. "$(dirname "$0")/lib.sh"
proc_start "$PROBE" pub state --domain "$DOM" --seed 41 --count 0 --period-ms 10
pub=$PROC_LAST
proc_start "$PROBE" sub state --domain "$DOM" --seed 41 --count 20 --expect liveliness --kill-pid "$pub" \
  --min-frac 0.8 --max-frac 1.5 --timeout-ms 20000
proc_wait "$PROC_LAST" 30 || { echo "FAIL: lost liveliness not reported in time"; exit 1; }
