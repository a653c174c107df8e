# test_kept_up.sh: tw_benchreport check's "kept up" on made-up fleet runs
# (bench/system/README.md): a run counts only when tw_loadgen delivered the
# nominal rate (>= 99 % of vehicles x rate, no failed write), >= 99 % of the
# window's states were estimated and the twin skipped none in the whole run
# (the window's count is not enough), a second shard's skips included. One
# fleet size per case. Then tw_benchreport window over two shards' stats
# files (their counters added up), the table's memory per vehicle, six twin
# configurations kept apart, the null twin against the twin and ddsperf's
# subscriber CPU per sample, and the alert goal.
# usage: test_kept_up.sh TW_BENCHREPORT WORKDIR
set -u
REPORT=$1 WORK=$2
mkdir -p "$WORK" || exit 2
R=$WORK/results.jsonl
# run N SEND_RATE_HZ WRITE_ERRORS RATIO SKIPPED_RUN SKIPPED_WINDOW: one fleet line of N vehicles at 100 Hz each.
run() {
  printf '{"kind":"fleet","twin_config":"default","vehicles":%s,"run":1,"twin_cpu_s":1,"twin_wall_s":14,"machine_busy":1,' "$1"
  printf '"loadgen":{"mode":"fleet","vehicles":%s,"rate_hz":100,"window_s":10,"states_sent":%s,"send_rate_hz":%s,' "$1" $(($2 * 10)) "$2"
  printf '"ratio":%s,"lat_median_us":80,"lat_p99_us":900,"write_errors":%s,"late_writes":0,"loadgen_cpu_share":0.1},' "$4" "$3"
  printf '"twin":{"samples":%s,"estimates":%s,"skipped":%s,"ns_validate":1,"ns_estimate":1,"ns_margins":1,"ns_predict":1},' $(($1 * 1300)) $(($1 * 1300)) "$5"
  printf '"twin_window":{"skipped":%s,"samples":%s,"estimates":%s,"cpu_s":0.5,"from_s":0,"to_s":10}}\n' "$6" $(($1 * 1000)) $(($1 * 1000))
}
{
  run 10 1000 0 1.0 0 0    # kept up
  run 11 1100 0 0.995 0 0  # kept up: 99.5 % estimated
  run 20 1000 0 1.0 0 0    # tw_loadgen sent 1000 of the 2000 states/s
  run 30 3000 2 1.0 0 0    # two failed writes
  run 40 4000 0 0.98 0 0   # 98 % estimated
  run 50 5000 0 1.0 7 0    # 7 skipped in the warm-up, none in the window
  run 60 6000 0 1.0 0 0 | sed 's/,"twin_window"/,"twin2":{"samples":1,"estimates":1,"skipped":4,"ns_validate":1,"ns_estimate":1,"ns_margins":1,"ns_predict":1},"twin_window"/'
} >"$R"
fail=0
expect() { # expect N STATUS WHY
  "$REPORT" check "$R" "$1" default
  rc=$?
  if [ "$rc" = "$2" ]; then echo "ok: $1 vehicles: check $rc ($3)"; else echo "FAIL: $1 vehicles: check $rc, expected $2 ($3)"; fail=1; fi
}
expect 10 0 "every condition met"
expect 11 0 "99.5 % of the states estimated"
expect 20 1 "tw_loadgen delivered half the nominal rate"
expect 30 1 "tw_loadgen's writes failed"
expect 40 1 "98 % of the states estimated"
expect 50 1 "the twin skipped samples in the warm-up"
expect 60 1 "the second shard's twin skipped samples"
"$REPORT" table "$R" | grep -q "^Largest fleet kept up in every run: 11 vehicles" ||
  { echo "FAIL: the table's largest fleet kept up is not 11:"; "$REPORT" table "$R" | grep "Largest"; fail=1; }
# two shards' stats over the window [10, 20]: from the lines at 9.5 to those at 20.5
# (each line stamped by the twin; the first one's banner is not a counters line)
printf 'tiltwin-twin: every vehicle\n{"t_s":9.5,"cpu_s":1.0,"skipped":1,"samples":100,"estimates":90}\n{"t_s":20.5,"cpu_s":2.5,"skipped":3,"samples":1100,"estimates":1090}\n' >"$WORK/a.txt"
printf '{"t_s":9.0,"cpu_s":0.5,"skipped":0,"samples":50,"estimates":50}\n{"t_s":9.5,"cpu_s":0.6,"skipped":0,"samples":60,"estimates":60}\n{"t_s":21.0,"cpu_s":1.1,"skipped":0,"samples":560,"estimates":560}\n' >"$WORK/b.txt"
echo '{"window_start_s":10,"window_end_s":20}' >"$WORK/lg.json"
got=$("$REPORT" window "$WORK/a.txt" "$WORK/b.txt" "$WORK/lg.json")
want='{"skipped":2,"samples":1500,"estimates":1500,"cpu_s":2.00,"from_s":9.500,"to_s":21.000}'
[ "$got" = "$want" ] && echo "ok: window over two shards" || { echo "FAIL: window over two shards: $got, expected $want"; fail=1; }
"$REPORT" window "$WORK/a.txt" "$WORK/no-such.txt" "$WORK/lg.json" >/dev/null 2>&1
[ $? = 2 ] && echo "ok: a missing stats file: exit 2" || { echo "FAIL: a missing stats file did not exit 2"; fail=1; }
# memory per vehicle between the smallest and largest fleet: (rss 60 - rss 10) / 50
sed -e 's/"vehicles":10,"run":1,/"vehicles":10,"run":1,"twin_rss_kib":20000,/' \
  -e 's/"vehicles":60,"run":1,/"vehicles":60,"run":1,"twin_rss_kib":20500,/' "$R" >"$WORK/rss.jsonl"
"$REPORT" table "$WORK/rss.jsonl" | grep -q "20000 KiB at 10 vehicles, 20500 KiB at 60: 10.0 KiB per vehicle" ||
  { echo "FAIL: memory per vehicle:"; "$REPORT" table "$WORK/rss.jsonl" | grep "memory"; fail=1; }
# the alert goal: TIP_IMMINENT's median <= its estimate's + one fsync alone + two ddsperf round trips
goal() { # goal FSYNC_US EXPECTED
  printf '{"kind":"alert","log":"disk (x)","runs":3,"kinds":[{"kind":1,"lat_us":[1100,1200,1141],"est_lat_us":[350,360,370],"compute_us":[90]}]}\n' >"$WORK/ag.jsonl"
  printf '{"kind":"fsync","log":"disk (x)","n":10,"gap_ms":700,"p50_us":%s,"max_us":900}\n{"kind":"ddsperf","mode":"listener","rate":"max","size":320,"p50_us":15,"p99_us":30}\n' "$1" >>"$WORK/ag.jsonl"
  "$REPORT" table "$WORK/ag.jsonl" | grep -q "= $3 us: $2\$" && echo "ok: alert goal with a $1 us fsync: $2" ||
    { echo "FAIL: alert goal with a $1 us fsync:"; "$REPORT" table "$WORK/ag.jsonl" | grep -A1 "alone"; fail=1; }
}
# nine configurations: the ninth is said on stderr and left out, not added into the eighth's
for c in c1 c2 c3 c4 c5 c6 c7 c8 c9; do
  run 10 1000 0 1.0 0 0 | sed "s/\"twin_config\":\"default\"/\"twin_config\":\"$c\"/"
done >"$WORK/nine.jsonl"
"$REPORT" table "$WORK/nine.jsonl" >"$WORK/nine.txt" 2>"$WORK/nine.err"
grep -q "configuration: c8\$" "$WORK/nine.txt" && ! grep -q "configuration: c9" "$WORK/nine.txt" &&
  [ "$(grep -c "more than 8 twin configurations: 'c9'" "$WORK/nine.err")" = 1 ] &&
  echo "ok: a ninth configuration left out and said" ||
  { echo "FAIL: nine configurations:"; cat "$WORK/nine.err"; grep configuration: "$WORK/nine.txt"; fail=1; }
# six configurations kept apart; the null twin (20 us per sample) against the twin (50 us) at one size;
# ddsperf's subscriber CPU per sample
for c in default unbatched threads2 gateway shards2 null; do
  run 10 1000 0 1.0 0 0 | sed "s/\"twin_config\":\"default\"/\"twin_config\":\"$c\"/"
  run 1000 100000 0 1.0 0 0 | sed "s/\"twin_config\":\"default\"/\"twin_config\":\"$c\"/"
done | sed '/"twin_config":"null"/s/"cpu_s":0.5,/"cpu_s":0.2,/' >"$WORK/null.jsonl"
sub() { # sub PACKING US PER_DATAGRAM: one ddsperf subscriber run
  printf '{"kind":"ddsperf_sub","mode":"waitset","packing":"%s","size":352,"keys":1000,"rate_asked_hz":100000,"rate_hz":99990,"datagrams_hz":%s,"samples_per_datagram":%s,"lost":0,"reports":5,"sub_cores":0.49,"us_per_sample":%s,"pub_cores":0.2,"pub_us_per_sample":2.00}\n' \
    "$1" "$(awk -v p="$3" 'BEGIN { print 99990 / p }')" "$3" "$2"
}
{ # three runs of each packing: each packing's median and range
  sub single 4.90 1.00; sub single 1.30 1.00; sub ddsperf 1.50 30.00; sub single 3.10 1.00; sub ddsperf 1.70 32.00
  sub ddsperf 1.60 31.00
} >>"$WORK/null.jsonl"
"$REPORT" table "$WORK/null.jsonl" >"$WORK/null.txt"
for want in "tiltwin-twin with DDS configuration: shards2" "tw_nulltwin (the twin's DDS path, no engine) with DDS configuration: null" \
  "null against default at 10 vehicles: 20.00 against 50.00 us per sample: the twin adds 30.00 us" \
  "352-byte samples, one datagram each (MaxMessageSize 600 B)), 3 runs:" \
  "received of 100000 sent, 1.0 per datagram, 0 lost (medians): 3.10 (1.30 .. 4.90) us CPU per" \
  "352-byte samples, as ddsperf packs them (its writes batched)), 3 runs:" \
  "received of 100000 sent, 31.0 per datagram, 0 lost (medians): 1.60 (1.50 .. 1.70) us CPU per" \
  "its publisher: 2.00 (2.00 .. 2.00) us per sample"; do
  tr -s ' ' <"$WORK/null.txt" | grep -qF "$want" && echo "ok: table says '$want'" || { echo "FAIL: the table lacks '$want'"; fail=1; }
done
# issue 17's summary line: the null twin at 1000 vehicles (0.2 s of CPU for 10^6 samples), ddsperf's subscriber
"$REPORT" summary "$WORK/null.jsonl" 7.5 | grep -q " dds_us_per_sample=0.20 ddsperf_sub_us=3.10 ddsperf_sub_batched_us=1.60\$" &&
  echo "ok: summary with the DDS path alone" || { echo "FAIL: summary:"; "$REPORT" summary "$WORK/null.jsonl" 7.5; fail=1; }
goal 700 "goal NOT met" 1090.0 # 1141 > 360 + 700 + 30
goal 800 "goal met" 1190.0     # 1141 <= 360 + 800 + 30
# and against ddsperf at the alert runs' pace (waitset, 100 Hz), when it was measured
paced() { # paced RTT_US EXPECTED BOUND
  goal 700 "goal NOT met" 1090.0
  printf '{"kind":"ddsperf","mode":"waitset","rate":"100Hz","size":320,"p50_us":%s,"p99_us":300}\n' "$1" >>"$WORK/ag.jsonl"
  "$REPORT" table "$WORK/ag.jsonl" | grep -q "(waitset, 100 Hz) $(awk -v r="$1" 'BEGIN { printf "%.1f", 2 * r }'): $3 us: $2\$" &&
    echo "ok: paced alert goal with a $1 us round trip: $2" ||
    { echo "FAIL: paced alert goal with a $1 us round trip:"; "$REPORT" table "$WORK/ag.jsonl" | grep "pace"; fail=1; }
}
paced 30 "NOT met" 1120.0 # 1141 > 360 + 700 + 60
paced 50 "met" 1160.0     # 1141 <= 360 + 700 + 100
exit $fail
