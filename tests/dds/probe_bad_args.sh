# probe_bad_args.sh: tw_probe and the shared DDS options reject bad arguments
# with one line on stderr naming the problem and exit status 2, before
# touching DDS.
. "$(dirname "$0")/lib.sh"
fail=0
bad() { # bad EXPECTED_TEXT ARGS...: tw_probe ARGS must fail with status 2 and print EXPECTED_TEXT
  want=$1
  shift
  "$PROBE" "$@" >/dev/null 2>"$TW_TMP/err"
  rc=$?
  lines=$(wc -l <"$TW_TMP/err")
  if [ "$rc" = 2 ] && [ "$lines" = 1 ] && grep -q -- "$want" "$TW_TMP/err"; then
    echo "ok: $* -> $(cat "$TW_TMP/err")"
  else
    echo "FAIL: $* -> status $rc, $lines lines: $(cat "$TW_TMP/err")"
    fail=1
  fi
}
bad "usage" 
bad "usage" talk state
bad "unknown topic" pub nosuchtopic
bad "unknown option" sub state --frobnicate 1
bad "'-3' is not an integer in 0..1e+07" pub state --count -3
bad "'1.5' is not an integer" pub state --count 1.5
bad "'x' is not a number in 0..100" sub state --max-frac x
bad "is not an integer" pub state --period-ms 1e9
bad "is not an integer" sub state --seed 12abc
bad "'(missing)' is not an integer" sub state --timeout-ms
bad "--expect must be" sub state --expect nothing
bad "--kill-pid needs" sub state --kill-pid 1234
bad "not a domain id" pub state --domain 231
bad "cannot read" pub state --dds-config "$TW_TMP/does-not-exist.xml"
bad "XML characters" pub state --dds-tag "a<b"
bad "needs a value" pub state --dds-trace
exit $fail
