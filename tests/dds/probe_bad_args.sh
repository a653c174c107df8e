# probe_bad_args.sh: tw_probe and the shared DDS options reject bad arguments
# with one line on stderr naming the problem and exit status 2, before
# touching DDS; --help and --version answer on stdout with status 0.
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
bad "no sub-command given (usage: tw_probe pub|sub" 
bad "unknown sub-command 'talk' (usage" talk state
bad "unknown option '--frob'" --frob
bad "unknown topic 'nosuchtopic'" pub nosuchtopic
bad "pub needs one TOPIC" pub
bad "sub needs one TOPIC" sub state alert
bad "unknown option '--frobnicate'" sub state --frobnicate 1
bad "--count: '-3' is not a whole number in \[0, 10000000\]" pub state --count -3
bad "'1.5' is not a whole number" pub state --count 1.5
bad "--max-frac: 'x' is not a number in \[0, 100\]" sub state --max-frac x
bad "--period-ms: '1e9' is not a whole number" pub state --period-ms 1e9
bad "--seed: '12abc' is not a whole number" sub state --seed 12abc
bad "option '--timeout-ms' needs a value" sub state --timeout-ms
bad "--expect must be deadline or liveliness: 'nothing'" sub state --expect nothing
bad "--kill-pid needs" sub state --kill-pid 1234
bad "--domain: '231' is not a domain id" pub state --domain 231
bad "--domain: 'x' is not a domain id" pub state --domain x
bad "cannot read" pub state --dds-config "$TW_TMP/does-not-exist.xml"
bad "XML characters" pub state --dds-tag "a<b"
bad "option '--dds-trace' needs a value" pub state --dds-trace
# --help and --version answer on stdout, status 0, nothing on stderr.
for args in "--help" "pub --help" "--version"; do
  # shellcheck disable=SC2086 # the words of args are the arguments
  if "$PROBE" $args >"$TW_TMP/out" 2>"$TW_TMP/err" && [ -s "$TW_TMP/out" ] && [ ! -s "$TW_TMP/err" ]; then
    echo "ok: $args -> $(head -n 1 "$TW_TMP/out")"
  else
    echo "FAIL: $args -> status $?, stderr: $(cat "$TW_TMP/err")"
    fail=1
  fi
done
exit $fail
