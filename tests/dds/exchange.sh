# exchange.sh: every topic type goes between separate processes over loopback
# with the project's QoS; each reader checks every field of 70 samples
# (covering trajectories of 0..64 points and alert reasons up to 160 chars).
# That the probe's tables hold every member of the IDL is dds_fields_idl.
. "$(dirname "$0")/lib.sh"
for t in $TW_TOPICS; do
  proc_start "$PROBE" sub "$t" --domain "$DOM" --seed 11 --count 70 --timeout-ms 20000
  eval "sub_$t=\$PROC_LAST"
  proc_start "$PROBE" pub "$t" --domain "$DOM" --seed 11 --count 0 --period-ms 5
  eval "pub_$t=\$PROC_LAST"
done
fail=0
for t in $TW_TOPICS; do
  eval "s=\$sub_$t p=\$pub_$t"
  proc_wait "$s" 30 || { echo "FAIL: $t did not arrive intact"; fail=1; }
  proc_stop "$p" || { echo "FAIL: $t publisher failed"; fail=1; }
done
exit $fail
