# install_moved.sh SRC BUILD DOMAIN: installs the build into a temporary root
# (DESTDIR, PREFIX /opt/tiltwin), moves the installed tree to another folder,
# then, with the build and source trees hidden behind empty tmpfs mounts in a
# private mount namespace and from an unrelated working directory, runs the
# demo fleet (monitor, twin, plant on loopback, the plant naming the shipped
# demo scenarios): vehicle 2 tips over and the monitor raises TIP_IMMINENT.
# A copy of bin/ without share/ must refuse, saying where it looked.
set -u
SRC=$1 BUILD=$2 DOM=$3
[ "$(id -u)" = 0 ] || { echo "SKIP: needs root to hide the source tree (unshare -m)"; exit 77; }
command -v unshare >/dev/null 2>&1 || { echo "FAIL: unshare is missing (Debian package util-linux)"; exit 1; }
T=$(mktemp -d "${TMPDIR:-/tmp}/twinst.XXXXXX") || exit 2
trap 'rm -rf "$T"' EXIT
trap 'exit 1' INT TERM HUP
fail() { echo "FAIL: $*"; exit 1; }

DESTDIR=$T/root cmake --install "$BUILD" --prefix /opt/tiltwin >"$T/install.log" 2>&1 ||
  fail "cmake --install: $(tail -n 3 "$T/install.log")"
I=$T/root/opt/tiltwin
for f in bin/tiltwin-plant bin/tiltwin-twin bin/tiltwin-monitor bin/tiltwin-pki share/tiltwin/chassis/ecolog570d.json \
  share/tiltwin/scenarios/slope_tipover.json share/tiltwin/scenarios/demo/slope.json share/tiltwin/dds/multihost.xml \
  share/tiltwin/dds/multihost-secure.xml; do
  [ -e "$I/$f" ] || fail "the installation lacks PREFIX/$f"
done
mkdir -p "$T/elsewhere" "$T/work" && mv "$I" "$T/elsewhere/tw" || fail "cannot move the installed tree"
cp "$SRC/tests/lib/proc.sh" "$T/proc.sh"
# Without share/ beside bin/: the twin says where it looked.
mkdir -p "$T/bare/bin" && cp "$T/elsewhere/tw/bin/tiltwin-twin" "$T/bare/bin/"

cat >"$T/inner.sh" <<INNER
set -u
. "$T/proc.sh"
trap 'proc_cleanup' EXIT
mount -t tmpfs none "$BUILD" && mount -t tmpfs none "$SRC" || { echo "FAIL: cannot hide the trees"; exit 1; }
[ -z "\$(ls -A "$SRC")" ] || { echo "FAIL: the source tree is still visible"; exit 1; }
cd "$T/work"
B=$T/elsewhere/tw/bin
export TILTWIN_DDS_TAG=twinst-$$
D="--domain $DOM"
unset TILTWIN_DATA_DIR
"$T/bare/bin/tiltwin-twin" \$D --duration 1 >bare.out 2>bare.err
echo "bare twin: status \$? \$(cat bare.err)"
proc_start "\$B/tiltwin-monitor" \$D --json --no-view --log alerts.jsonl >mon.out 2>mon.err
mon=\$PROC_LAST
proc_start "\$B/tiltwin-twin" \$D >twin.out 2>twin.err
twin=\$PROC_LAST
sleep 1
"\$B/tiltwin-plant" run demo/obstacle demo/slope demo/idle \$D --realtime --duration 4 --log plant.jsonl \
  >plant.out 2>plant.err
echo "plant: status \$? \$(cat plant.err)"
sleep 0.5
proc_stop "\$mon"; echo "monitor: status \$?"
proc_stop "\$twin"; echo "twin: status \$?"
grep -c '"kind":"TIP_IMMINENT","severity":"CRITICAL","state":"RAISED"' mon.out | sed 's/^/TIP_IMMINENT raised: /'
grep -o '"vehicle_id":[0-9]*,"monitor_id":[0-9]*,"kind":"TIP_IMMINENT","severity":"CRITICAL","state":"RAISED"' mon.out |
  head -n 1
INNER
unshare -m --propagation private sh "$T/inner.sh" >"$T/inner.out" 2>&1
cat "$T/inner.out"
grep -q "^FAIL" "$T/inner.out" && fail "in the namespace"
grep -q "bare twin: status 2 tiltwin-twin: cannot find 'chassis/ecolog570d.json': no readable $T/bare/bin/../share/tiltwin/chassis/ecolog570d.json" \
  "$T/inner.out" || fail "a program without its share/ did not refuse saying where it looked"
grep -q "plant: status 0 .*3 vehicles\|plant: status 0 .*1 tipped over" "$T/inner.out" || fail "the installed plant did not run the demo fleet"
grep -q "monitor: status 0" "$T/inner.out" && grep -q "twin: status 0" "$T/inner.out" || fail "monitor or twin failed"
grep -q '"vehicle_id":2,.*"TIP_IMMINENT"' "$T/inner.out" || fail "no TIP_IMMINENT for vehicle 2 (the slope)"
echo PASS
