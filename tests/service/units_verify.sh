# units_verify.sh BUILD: installs the build into a temporary prefix (the
# units then name programs that exist) and runs `systemd-analyze verify` on
# an instance of each unit; a unit naming a missing program must fail it (so
# the check can fail at all).
set -u
BUILD=$1
command -v systemd-analyze >/dev/null 2>&1 || { echo "SKIP: systemd-analyze is not installed (Debian package systemd)"; exit 77; }
T=$(mktemp -d "${TMPDIR:-/tmp}/twunits.XXXXXX") || exit 2
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cmake --install "$BUILD" --prefix "$T/prefix" >"$T/install.log" 2>&1 || fail "cmake --install: $(tail -n 3 "$T/install.log")"
cd "$T/prefix/lib/systemd/system" || fail "no lib/systemd/system in the installation"
for role in plant twin monitor; do
  u=tiltwin-$role@.service
  grep -q "^ExecStart=$T/prefix/bin/tiltwin-$role " "$u" || fail "$u does not start $T/prefix/bin/tiltwin-$role"
  grep -q "^Type=notify$" "$u" && grep -q "^WatchdogSec=" "$u" && grep -q "^Restart=on-failure$" "$u" &&
    grep -q "^EnvironmentFile=/etc/tiltwin/$role-%i.env$" "$u" || fail "$u lacks Type=notify, WatchdogSec, Restart or its EnvironmentFile"
  systemd-analyze verify --man=no "./tiltwin-$role@fleet1.service" >"$T/$role.log" 2>&1 ||
    fail "systemd-analyze verify $u: $(cat "$T/$role.log")"
  echo "ok: systemd-analyze verify tiltwin-$role@fleet1.service"
done
sed "s|^ExecStart=$T/prefix/bin/|ExecStart=$T/nowhere/|" tiltwin-twin@.service >tiltwin-broken@.service
systemd-analyze verify --man=no ./tiltwin-broken@x.service >"$T/broken.log" 2>&1 &&
  fail "verify accepted a unit whose program does not exist"
echo "ok: a unit naming a missing program fails verify: $(head -n 1 "$T/broken.log")"
[ -s "$T/prefix/share/tiltwin/systemd/tiltwin.env.example" ] || fail "no example environment file installed"
echo PASS
