#!/bin/sh
# tiltwin-twin's bad arguments, files and environment: each a one-line error
# on stderr and exit status 2; --help exits 0.
set -u
twin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
expect2() {
  what=$1
  shift
  "$@" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  lines=$(grep -c 'tiltwin-twin:' "$tmp/err")
  if [ "$rc" -ne 2 ] || [ "$lines" -ne 1 ]; then
    echo "FAIL: $what: exit $rc, stderr: $(head -c 300 "$tmp/err")"
    fails=$((fails + 1))
  else
    echo "ok: $what: $(grep -m1 'tiltwin-twin:' "$tmp/err")"
  fi
}
printf '{ "name": ' >"$tmp/broken.json"
expect2 "unknown option" "$twin" --frobnicate
expect2 "missing value" "$twin" --horizon
expect2 "horizon not a number" "$twin" --horizon soon
expect2 "horizon out of range" "$twin" --horizon -3
expect2 "points not a whole number" "$twin" --points 2.5
expect2 "too many points" "$twin" --points 1000
expect2 "threads not a whole number" "$twin" --threads 1.5
expect2 "too many threads" "$twin" --threads 9
expect2 "predict-every out of range" "$twin" --predict-every -1
expect2 "bad domain" "$twin" --domain 999
expect2 "unexpected argument" "$twin" extra
expect2 "unreadable DDS config" "$twin" --dds-config "$tmp/none.xml"
expect2 "missing chassis file" "$twin" --chassis "$tmp/none.json"
expect2 "malformed chassis file" "$twin" --chassis "$tmp/broken.json"
expect2 "bad TILTWIN_DOMAIN" env TILTWIN_DOMAIN=abc "$twin" --duration 1
expect2 "a flag given a value" "$twin" --tyres-slide=yes
grep -q "option .--tyres-slide. takes no value" "$tmp/err" || { echo "FAIL: a flag given a value: $(cat "$tmp/err")"; fails=$((fails + 1)); }
"$twin" --help 2>/dev/null | grep -q -- "--tyres-slide:" || { echo "FAIL: --help does not say --tyres-slide"; fails=$((fails + 1)); }
"$twin" --help 2>/dev/null | grep -q -- "--tyre-damping NS_PER_M:" || { echo "FAIL: --help does not say --tyre-damping"; fails=$((fails + 1)); }
expect2 "a negative tyre damping" "$twin" --tyres-slide --tyre-damping -1
grep -q -- "--tyre-damping" "$tmp/err" || { echo "FAIL: a negative tyre damping: $(cat "$tmp/err")"; fails=$((fails + 1)); }
"$twin" --help >/dev/null 2>&1 || { echo "FAIL: --help exit $?"; fails=$((fails + 1)); }
"$twin" --version >/dev/null 2>&1 || { echo "FAIL: --version exit $?"; fails=$((fails + 1)); }
[ "$fails" -eq 0 ] && echo PASS
exit "$fails"
