# notify.sh SRC DOMAIN LISTEN PLANT TWIN MONITOR: each program as systemd
# runs it (NOTIFY_SOCKET at a notify_listen socket, WATCHDOG_USEC 200 ms,
# DDS Security on with its role's identity): READY=1 arrives, then watchdog
# pings every 100 ms (4..11 in the second after READY), and SIGTERM ends it
# with status 0 and STOPPING=1 within 1 s.
set -u
SRC=$1 DOM=$2 LISTEN=$3 PLANT=$4 TWIN=$5 MON=$6
. "$SRC/tests/lib/proc.sh"
T=$(mktemp -d "${TMPDIR:-/tmp}/twsvc.XXXXXX") || exit 2
trap 'proc_cleanup; rm -rf "$T"' EXIT
trap 'exit 1' INT TERM HUP
fail() {
  echo "FAIL: $*"
  for f in "$T"/*.err "$T"/*.notify; do [ -s "$f" ] && { echo "--- $f"; tail -n 5 "$f"; }; done
  exit 1
}
export TILTWIN_DDS_TAG=twsvc-$$
sh "$SRC/scripts/pki.sh" "$T/pki" >"$T/pki.log" 2>&1 || fail "pki.sh: $(cat "$T/pki.log")"

ms() { echo $(($(date +%s%N) / 1000000)); }
# service NAME ROLE CMD...: runs CMD as a Type=notify service would and checks the protocol.
service() {
  name=$1 role=$2
  shift 2
  proc_start "$LISTEN" "$T/$name.sock" 30 >"$T/$name.notify" 2>"$T/$name.listen.err"
  lpid=$PROC_LAST
  n=0
  until grep -q listening "$T/$name.notify"; do
    n=$((n + 1)); [ "$n" -gt 100 ] && fail "notify_listen did not start"; sleep 0.05
  done
  NOTIFY_SOCKET=$T/$name.sock WATCHDOG_USEC=200000 proc_start "$@" --domain "$DOM" --security "$T/pki/$role" \
    >"$T/$name.out" 2>"$T/$name.err"
  pid=$PROC_LAST
  n=0
  until grep -q " READY=1" "$T/$name.notify"; do
    proc_alive "$pid" || fail "$name ended before READY=1"
    n=$((n + 1)); [ "$n" -gt 200 ] && fail "$name sent no READY=1 within 10 s"; sleep 0.05
  done
  ready=$(grep " READY=1" "$T/$name.notify" | head -n 1 | cut -d' ' -f1)
  sleep 1.2
  pings=$(awk -v r="$ready" '$2 == "WATCHDOG=1" && $1 > r && $1 <= r + 1000' "$T/$name.notify" | wc -l)
  [ "$pings" -ge 4 ] && [ "$pings" -le 11 ] || fail "$name: $pings watchdog pings in the second after READY (4..11)"
  t0=$(ms)
  kill -TERM "$pid"
  while proc_alive "$pid"; do
    [ $(($(ms) - t0)) -gt 3000 ] && break
    sleep 0.01
  done
  dt=$(($(ms) - t0))
  proc_wait "$pid" 5
  rc=$?
  [ "$rc" = 0 ] || fail "$name: exit status $rc after SIGTERM"
  [ "$dt" -lt 1000 ] || fail "$name took $dt ms to stop after SIGTERM (at most 1000)"
  sleep 0.1
  grep -q " STOPPING=1" "$T/$name.notify" || fail "$name sent no STOPPING=1"
  proc_stop "$lpid"
  echo "ok: $name: READY=1 at $ready ms, $pings watchdog pings in the next second, stopped $dt ms after SIGTERM (status 0)"
}

service plant plant "$PLANT" run idle_flat --realtime --duration 60 --quiet
service twin twin "$TWIN"
service monitor monitor "$MON" --no-view --log "$T/alerts.jsonl"
echo PASS
