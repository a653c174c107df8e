# fleet_lib.sh: what the fleet failover tests (test_fleet_netns.sh: whole
# twins killed, stopped, restarted; test_fleet_hang.sh: one worker thread
# hung) check on a sys_rec recording: which twin's writer each vehicle's
# estimates came from, how long the standby took to take over, that every
# STALE_TWIN raised cleared, and how many estimates arrived twice. Source it
# after lib.sh. The checks print "FAIL: ..." and return 1, so that a test
# reports every failed check before it fails.
DEADLINE=0.2      # s, TW_QOS_ESTIMATE_DEADLINE_NS (and the estimate lease): the readers hand a vehicle over after it
TAKEOVER_MIN=0.15 # s: sooner than the deadline (less a sample and margin) no reader lets the standby in
TAKEOVER_MAX=0.4  # s: the deadline, the standby's next sample (10 ms) and a loaded machine's wake-ups

# twin_guid FILE [WORKER]: the GUID of the estimate writer of worker WORKER
# (default 0) that the twin whose stderr is FILE announced.
twin_guid() {
  sed -n "s/.*worker ${2:-0}'s estimate writer \([0-9a-f]*\)\$/\1/p" "$1"
}

# fleet_runs REC VEHICLE NAME=GUID...: VEHICLE's estimates in REC as runs of
# one writer each, in order, one line per run: "NAME FIRST_NS LAST_NS GAP",
# the receive times (ns, wall clock) of the run's first and last estimate and
# the gap (s) since the previous run's last ("-" for the first run). A
# writer not named is "other".
fleet_runs() {
  _fr_rec=$1 _fr_v=$2
  shift 2
  awk -v v="$_fr_v" -v names="$*" '
    BEGIN { n = split(names, a, " "); for (i = 1; i <= n; i++) { split(a[i], kv, "="); name[kv[2]] = kv[1] } }
    index($0, "\"topic\":\"estimate\"") && index($0, "\"vehicle\":" v ",") {
      match($0, /"recv_ns":[0-9.e+]+/); t = substr($0, RSTART + 10, RLENGTH - 10) + 0
      match($0, /"writer":"[0-9a-f?]+"/); w = substr($0, RSTART + 10, RLENGTH - 11)
      n = (w in name) ? name[w] : "other"
      if (n != last) {
        if (last != "") printf "%s %.0f %.0f %s\n", last, first, lt, gap
        gap = last == "" ? "-" : sprintf("%.3f", (t - lt) / 1e9); first = t
      }
      last = n; lt = t
    }
    END { if (last != "") printf "%s %.0f %.0f %s\n", last, first, lt, gap }' "$_fr_rec"
}

# fleet_writers REC VEHICLE NAME=GUID...: the writers, by NAME, that
# VEHICLE's estimates in REC came from, in order, one word per change, with
# the gap (s) at each change: "P0 S0(0.201) P0(0.055)".
fleet_writers() {
  fleet_runs "$@" | awk '{ printf "%s%s", sep, $1; if ($4 != "-") printf "(%s)", $4; sep = " " } END { print "" }'
}

# fleet_plain WRITERS: fleet_writers' answer without the gaps.
fleet_plain() {
  echo "$1" | sed 's/([0-9.]*)//g'
}

# fleet_check_takeovers VEHICLE WRITERS NAME COUNT: the first COUNT changes
# to writer NAME in WRITERS (fleet_writers) came TAKEOVER_MIN..TAKEOVER_MAX s
# after the vehicle's previous estimate.
fleet_check_takeovers() {
  _ft_ok=0
  for _ft_gap in $(echo "$2" | tr ' ' '\n' | sed -n "s/^$3(\([0-9.]*\))\$/\1/p" | head -n "$4"); do
    ge "$_ft_gap" "$TAKEOVER_MIN" && ge "$TAKEOVER_MAX" "$_ft_gap" && continue
    echo "FAIL: vehicle $1: $3 took over after $_ft_gap s, not $TAKEOVER_MIN..$TAKEOVER_MAX"
    _ft_ok=1
  done
  return $_ft_ok
}

# fleet_check_stale_cleared REC VEHICLE: every STALE_TWIN raised for VEHICLE
# (at the lease that handed it over) was cleared (by the next twin's first
# estimate), and its estimates never stopped for longer than TAKEOVER_MAX.
fleet_check_stale_cleared() {
  _fs_r=$(count_alerts "$1" --kind STALE_TWIN --state RAISED --vehicle "$2")
  _fs_c=$(count_alerts "$1" --kind STALE_TWIN --state CLEARED --vehicle "$2")
  _fs_gap=$("$SYS_CHECK" gap "$1" estimate "$2")
  echo "vehicle $2: $_fs_r STALE_TWIN raised, $_fs_c cleared; longest gap between estimates $_fs_gap s"
  _fs_ok=0
  [ "$_fs_r" = "$_fs_c" ] || { echo "FAIL: vehicle $2: $_fs_r STALE_TWIN raised, only $_fs_c cleared"; _fs_ok=1; }
  ge "$TAKEOVER_MAX" "$_fs_gap" || { echo "FAIL: vehicle $2: estimates stopped for $_fs_gap s"; _fs_ok=1; }
  return $_fs_ok
}

# fleet_check_never_stale REC VEHICLE: no STALE_TWIN for VEHICLE (its twin never stopped).
fleet_check_never_stale() {
  _fn=$(count_alerts "$1" --kind STALE_TWIN --state RAISED --vehicle "$2")
  [ "$_fn" -eq 0 ] && return 0
  echo "FAIL: $_fn STALE_TWIN for vehicle $2, whose twin never stopped"
  return 1
}

# fleet_doubled REC: the number of estimates in REC for a (vehicle,
# state_seq) that had one already: one state's estimate from two twins.
fleet_doubled() {
  awk 'index($0, "\"topic\":\"estimate\"") {
    match($0, /"vehicle":[0-9]+/); v = substr($0, RSTART + 10, RLENGTH - 10)
    match($0, /"state_seq":[0-9]+/); s = substr($0, RSTART + 12, RLENGTH - 12)
    if (seen[v " " s]++) d++ } END { print d + 0 }' "$1"
}
