# deadline.sh: a writer that falls silent (process alive, no more samples) is
# reported by requested_deadline_missed about one deadline period after its
# last sample (measured from its source timestamp), for each topic with a
# deadline (state, truth, estimate). Accepted: 0.95 to 1.8 deadline periods
# (the timer restarts at each arrival, so never less than one period).
. "$(dirname "$0")/lib.sh"
fail=0
subs=""
for t in state truth estimate; do
  proc_start "$PROBE" pub "$t" --domain "$DOM" --seed 31 --count 40 --period-ms 10
  proc_start "$PROBE" sub "$t" --domain "$DOM" --seed 31 --count 30 --expect deadline \
    --min-frac 0.95 --max-frac 1.8 --timeout-ms 20000
  subs="$subs $PROC_LAST"
done
for s in $subs; do
  proc_wait "$s" 30 || { echo "FAIL: deadline miss not reported in time (pid $s)"; fail=1; }
done
exit $fail
