#!/bin/sh
# test_campaign_dds.sh: tiltwin-campaign --mode dds on loopback (no root).
#  - specs with dds-mode faults refused with one line and status 2 before
#    anything runs: a network fault in inproc mode, an unknown host, a bad
#    host name, a negative time, a loss over 100 %, an unknown signal, a
#    network fault without hosts;
#  - three runs side by side (--jobs 3) through the real plant, twin and
#    monitor, each with the plant's state stream lost from 1 s for 0.5 s
#    (detected as STALE_PLANT 0.08 .. 0.12 s after, as inproc scores it):
#    a baseline without a network or process fault (no STALE but the
#    drop's); SIGKILL of the twin at 3 s, restarted at 5 s; SIGSTOP of the
#    twin at 3 s, SIGCONT at 5 s. Each of these two raises STALE_TWIN for
#    vehicle 1 from its last estimate (raise_t 2.85 .. 3.05 s: the
#    campaign's clock starts with the plant's, at its READY=1, and polls
#    every 5 ms; the plant computes a sample up to a step before its time),
#    that clears once estimates are back (5.0 .. 6.5 s: a restarted twin
#    needs its start-up and discovery, under ASan too), no STALE_PLANT from
#    the fault on; the alert log and the late reader hold the same events,
#    none twice;
#  - Ctrl-C twice: the workers are killed, and with them every plant, twin
#    and monitor they started (nothing of the run's is left running).
# usage: test_campaign_dds.sh TILTWIN-CAMPAIGN SOURCE_DIR   (TILTWIN_DOMAIN: the test's domain)
set -uf
prog=$1 src=$2
. "$src/tests/lib/proc.sh"
tmp=$(mktemp -d)
trap 'proc_cleanup; rm -rf "$tmp"' EXIT
. "$src/tests/campaign/lib.sh"
idle=$src/config/scenarios/idle_flat.json

# ---------------------------------------------------------------- refused specs
# spec NAME EXTRA-TOP-LEVEL-JSON [FAULT-ENTRY]: a spec with those fields (no plant fault by default).
spec() {
  _fault=${3:-'{"kind": "none"}'}
  cat >"$tmp/$1.json" <<EOS
{"name": "$1", "duration": [7, "s"], "scenarios": [{"file": "$idle"}], "faults": [$_fault], $2}
EOS
}
HOSTS='"hosts": [{"name": "p1", "role": "plant", "vehicles": 2}, {"name": "tw", "role": "twin"}, {"name": "mo", "role": "monitor"}]'
spec inproc_net "$HOSTS, \"network\": [{\"host\": \"p1\", \"loss_percent\": 100, \"at\": [4, \"s\"]}]"
refused inproc_net "field 'hosts': a dds-mode field" "$tmp/inproc_net.json"
spec inproc_proc '"process": [{"target": "twin", "signal": "KILL", "at": [4, "s"]}]'
refused inproc_proc "field 'process': a dds-mode field" "$tmp/inproc_proc.json" --mode inproc
spec unknown_host "$HOSTS, \"network\": [{\"host\": \"p9\", \"loss_percent\": 30, \"at\": [4, \"s\"]}]"
refused unknown_host "field 'network\[0\].host': .*'p9'" "$tmp/unknown_host.json" --mode dds
spec bad_host_name '"hosts": [{"name": "plant 1", "role": "plant", "vehicles": 2}, {"name": "tw", "role": "twin"}, {"name": "mo", "role": "monitor"}]'
refused bad_host_name "field 'hosts\[0\].name'" "$tmp/bad_host_name.json" --mode dds
spec negative_at '"process": [{"target": "twin", "signal": "STOP", "at": [-1, "s"]}]'
refused negative_at "process\[0\].at" "$tmp/negative_at.json" --mode dds
spec loss_over "$HOSTS, \"network\": [{\"host\": \"p1\", \"loss_percent\": 130, \"at\": [4, \"s\"]}]"
refused loss_over "network\[0\].loss_percent" "$tmp/loss_over.json" --mode dds
spec negative_loss "$HOSTS, \"network\": [{\"host\": \"p1\", \"loss_percent\": -5, \"at\": [4, \"s\"]}]"
refused negative_loss "network\[0\].loss_percent" "$tmp/negative_loss.json" --mode dds
spec unknown_signal '"process": [{"target": "twin", "signal": "HUP", "at": [4, "s"]}]'
refused unknown_signal "field 'process\[0\].signal'" "$tmp/unknown_signal.json" --mode dds
spec net_no_hosts '"network": [{"host": "p1", "loss_percent": 30, "at": [4, "s"]}]'
refused net_no_hosts "field 'network\[0\].host': a network fault needs" "$tmp/net_no_hosts.json" --mode dds

# ---------------------------------------------------------------- process faults
spec proc '"baseline": true,
           "process": [{"target": "twin", "signal": "KILL", "at": [3, "s"], "duration": [2, "s"]},
                       {"target": "twin", "signal": "STOP", "at": [3, "s"], "duration": [2, "s"]}]' \
  '{"kind": "drop_samples", "magnitudes": [1.0], "onsets": [[1], "s"], "duration": [0.5, "s"]}'
t0=$(date +%s.%N)
"$prog" "$tmp/proc.json" --out "$tmp/proc" --mode dds --jobs 3 --no-plots 2>"$tmp/proc.err" ||
  fail "process faults: status $?: $(tail -c 300 "$tmp/proc.err")"
t1=$(date +%s.%N)
csv=$tmp/proc/runs.csv
is "baseline run: disturbance" "$(get "$csv" 0 disturbance)" none
# without a network or process fault its STALE columns cover the whole run: the drop's
is "baseline run: STALE_PLANT, STALE_TWIN vehicles" "$(get "$csv" 0 stale_plant_vehicles) $(get "$csv" 0 stale_twin_vehicles)" "1 1"
check "baseline run: STALE_PLANT raise_t (s)" "$(get "$csv" 0 stale_plant_raise_s)" 0.95 1.01
check "baseline run: STALE_PLANT cleared at (s)" "$(get "$csv" 0 stale_plant_clear_s)" 1.5 1.6
is "baseline run: expected, detected" "$(get "$csv" 0 expect_stale_twin) $(get "$csv" 0 dist_detected)" " "
is "baseline run: the late reader's events" "$(get "$csv" 0 alerts_late)" "$(get "$csv" 0 alerts_logged)"
# the plant's own fault, scored as inproc scores it: the state stream lost
# from 1 s raises STALE_PLANT stale_plant (0.1 s) after the last state
for r in 0 1 2; do
  is "run $r: plant fault detected" "$(get "$csv" $r expected) $(get "$csv" $r detected)" "STALE_PLANT 1"
  check "run $r: its STALE_PLANT latency (s)" "$(get "$csv" $r latency_s)" 0.08 0.12
done
for r in 1 2; do
  d=$(get "$csv" $r disturbance)
  is "run $r: status" "$(get "$csv" $r status)" ok
  is "$d: STALE_TWIN expected for" "$(get "$csv" $r expect_stale_twin)" 1
  is "$d: STALE_TWIN raised for" "$(get "$csv" $r stale_twin_vehicles)" 1
  is "$d: STALE_PLANT raised for" "$(get "$csv" $r stale_plant_vehicles)" ""
  is "$d: detected" "$(get "$csv" $r dist_detected)" 1
  is "$d: cleared" "$(get "$csv" $r dist_cleared)" 1
  check "$d: applied at (s)" "$(get "$csv" $r dist_start_s)" 3.0 3.1
  check "$d: STALE_TWIN raise_t (s)" "$(get "$csv" $r stale_twin_raise_s)" 2.85 3.05
  check "$d: STALE_TWIN cleared at (s)" "$(get "$csv" $r stale_twin_clear_s)" 5.0 6.5
  logged=$(get "$csv" $r alerts_logged)
  check "$d: alert events in the log (the STALE_TWIN's raise and clear, a pause of the plant's under load)" \
    "$logged" 2 100
  is "$d: ... and the late reader's" "$(get "$csv" $r alerts_late)" "$logged"
  is "$d: lost" "$(get "$csv" $r alerts_lost)" 0
  is "$d: extra" "$(get "$csv" $r alerts_extra)" 0
  is "$d: doubled" "$(get "$csv" $r alerts_doubled)" 0
  # an alert cleared as "vehicle left" while it drives on (its STALE_TWIN: a
  # lost writer used to dispose the vehicle at the stalled reader)
  is "$d: dropped" "$(get "$csv" $r alerts_dropped)" 0
  echo "info: $d: STALE alerts before it: $(get "$csv" $r false_STALE_PLANT) STALE_PLANT, $(get "$csv" $r false_STALE_TWIN) STALE_TWIN"
done
# side by side: three 7 s runs (start-up 1 s, late reader 2 s) in about one run's time
check "three runs with --jobs 3: wall time (s)" "$(echo "$t1 - $t0" | bc)" 9 20
[ -s "$tmp/proc/summary.md" ] || fail "no summary.md"

# ---------------------------------------------------------------- the twin told the machine's tyres
# every run folder says how its processes were started (commands.txt); the
# twin of a scenario whose tyres slide (the paper's ADAMS tyre) gets
# --tyres-slide, as tws_run's inproc twin does, and one of tyres that grip not
cmds=$tmp/proc/worlds/run-000000/commands.txt
grep -q '^plant: ' "$cmds" && grep -q '^monitor: ' "$cmds" || fail "commands.txt lacks the plant or the monitor: $(cat "$cmds")"
grep '^twin: ' "$cmds" | grep -vq -- '--tyres-slide' || fail "idle_flat's twin: $(grep '^twin: ' "$cmds")"
cat >"$tmp/adams.json" <<EOS
{"name": "adams", "duration": [2, "s"], "scenarios": [{"file": "$src/config/scenarios/paper_obstacle_adams.json"}], "faults": [{"kind": "none"}]}
EOS
"$prog" "$tmp/adams.json" --out "$tmp/adams" --mode dds --no-plots 2>"$tmp/adams.err" ||
  fail "ADAMS tyres: status $?: $(tail -c 300 "$tmp/adams.err")"
grep '^twin: ' "$tmp/adams/worlds/run-000000/commands.txt" | grep -q -- ' --tyres-slide --tyre-damping 0' ||
  fail "ADAMS tyres: the twin was not told: $(cat "$tmp/adams/worlds/run-000000/commands.txt")"
echo "ok: the twin is told the tyres slide (and have no damping) on the paper's ADAMS tyres, not on idle_flat's"

# ---------------------------------------------------------------- Ctrl-C twice
spec long '"repeat": 2, "process": [{"target": "monitor", "signal": "STOP", "at": [3, "s"], "duration": [1, "s"]}]'
proc_start "$prog" "$tmp/long.json" --out "$tmp/long" --mode dds --no-plots 2>"$tmp/long.err"
pid=$PROC_LAST
wait_until 10 grep -q "alert ids continue" "$tmp/long/worlds/run-000000/monitor.err" 2>/dev/null ||
  fail "Ctrl-C: the run's monitor did not start"
sleep 1
kill -INT "$pid"
sleep 0.3
kill -INT "$pid"
proc_wait "$pid" 20
rc=$?
sleep 0.2 # the kernel's PR_SET_PDEATHSIG: the children die with their worker
left=$(grep -las "$tmp/long/world[s]" /proc/[0-9]*/cmdline) # [s]: not grep's own command line
is "Ctrl-C twice: exit status" "$rc" 130
is "Ctrl-C twice: processes of the run left" "$left" ""
finish
