#!/bin/sh
# Browser test of the live view: Debian's chromium, headless, driven through
# the DevTools protocol (live_view.js, puppeteer-core from npm at the
# committed lockfile, pointed at /usr/bin/chromium: nothing downloads a
# browser) on the monitor's page during the demo fleet (config/scenarios/
# demo/). The page lists the three vehicles; the TIP_IMMINENT tile appears
# within 1 s of the Alert sample's arrival (sys_rec, same wall clock; at
# most 0.2 s before it, the stream and DDS race); the page says "stale"
# within 3 s of the monitor stopping (SIGSTOP) and "live" again after; the
# tipping vehicle's page opens; no error in the browser's console.
# Screenshots (live_view.png, stale.png, vehicle.png) stay in the test's
# work folder.
. "$(dirname "$0")/../system/lib.sh"
. "$(dirname "$0")/../system/http_lib.sh"

[ -x /usr/bin/chromium ] || fail "no /usr/bin/chromium (Debian package chromium)"
command -v node >/dev/null && command -v npm >/dev/null || fail "node and npm are needed (Debian packages nodejs npm)"
# puppeteer-core at the lockfile's version, once per build tree.
NODE_DIR=$SYS_WORK/../node
LOCK=$SYS_SRC/tests/browser/package-lock.json
if ! cmp -s "$LOCK" "$NODE_DIR/package-lock.json" 2>/dev/null || [ ! -d "$NODE_DIR/node_modules/puppeteer-core" ]; then
  rm -rf "$NODE_DIR" && mkdir -p "$NODE_DIR" || fail "cannot make $NODE_DIR"
  cp "$SYS_SRC/tests/browser/package.json" "$LOCK" "$NODE_DIR/"
  (cd "$NODE_DIR" && PUPPETEER_SKIP_DOWNLOAD=1 npm ci --ignore-scripts --no-audit --no-fund) >"$WORK/npm.out" 2>&1 ||
    fail "npm ci failed: $(tail -n 5 "$WORK/npm.out")"
fi

start_twin_monitor --http 127.0.0.1:0
http_url MON_URL "$WORK/mon.err"
NODE_PATH=$NODE_DIR/node_modules sys_start browser node "$SYS_SRC/tests/browser/live_view.js" "$MON_URL/" "$MON_PID" "$WORK"
BROWSER_PID=$PROC_LAST
# chromium is node's child: its pid joins the ones every exit path stops.
CHROME_PID=""
wait_until 20 test -s "$WORK/chromium.pid" && CHROME_PID=$(cat "$WORK/chromium.pid") && PROC_PIDS="$PROC_PIDS $CHROME_PID"
wait_until 20 test -e "$WORK/ready" || fail "the browser did not get the page live"
D=$SYS_SRC/config/scenarios/demo
sys_start demo.plant "$SYS_PLANT" run "$D/obstacle.json" "$D/slope.json" "$D/idle.json" $DDS --realtime \
  --log "$WORK/demo.plant.jsonl"
PLANT_PID=$PROC_LAST
proc_wait "$BROWSER_PID" 60
rc=$?
# node closed the browser on its way out (or proc_wait killed node: then stop it here)
if [ -n "$CHROME_PID" ]; then
  wait_until 5 sh -c "! kill -0 $CHROME_PID 2>/dev/null" || kill -KILL "$CHROME_PID" 2>/dev/null
  proc_forget "$CHROME_PID"
fi
proc_wait "$PLANT_PID" 60 || fail "the plant failed (status $?)"
sleep 0.3
stop_twin_monitor
[ $rc -eq 0 ] || fail "the browser test failed: $(cat "$WORK/browser.out")"
[ -s "$WORK/live_view.png" ] || fail "no screenshot"

# When the Alert sample arrived (sys_rec's wall clock) against when the tile appeared.
RES=$(cat "$WORK/browser.out")
seen=$(echo "$RES" | sed -n 's/.*"tip_seen_ms":\([0-9]*\).*/\1/p')
veh=$(echo "$RES" | sed -n 's/.*"tip_vehicle":\([0-9]*\).*/\1/p')
recv=$(grep '"topic":"alert"' "$WORK/rec.jsonl" | grep '"kind":"TIP_IMMINENT","severity":"CRITICAL","state":"RAISED"' |
  grep "\"vehicle_id\":$veh," | head -n 1 | sed -n 's/.*"recv_ns":\([0-9.e+]*\),.*/\1/p')
[ -n "$seen" ] && [ -n "$recv" ] || fail "no page time ($seen) or no Alert sample ($recv) for vehicle $veh"
lag=$(awk -v s="$seen" -v r="$recv" 'BEGIN { printf "%d", s - r / 1e6 }')
[ "$lag" -le 1000 ] && [ "$lag" -ge -200 ] || fail "the TIP_IMMINENT tile appeared $lag ms after its Alert sample (bounds -200..1000)"
echo "PASS: $RES; the tile appeared $lag ms after the Alert sample"
