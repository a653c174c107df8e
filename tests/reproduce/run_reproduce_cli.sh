#!/bin/sh
# run_reproduce_cli.sh: tiltwin-reproduce's command line without running a
# situation: --help and -h print the usage on stdout and exit 0, --version
# prints "tiltwin-reproduce VERSION" and exits 0, and an unknown option, a
# missing or empty value or a stray argument exit 2 with exactly one given
# line on stderr and nothing on stdout.
# Usage: run_reproduce_cli.sh TILTWIN_REPRODUCE VERSION WORKDIR
set -u
exe=$1 version=$2 work=$3
fail=0
mkdir -p "$work" || exit 1
out="$work/cli-stdout.txt" err="$work/cli-stderr.txt"

# run WHAT STATUS ARGS...: runs the program, complains unless it exits STATUS
run() {
  what=$1 want=$2; shift 2
  "$exe" "$@" >"$out" 2>"$err"
  rc=$?
  [ "$rc" -eq "$want" ] || { echo "$what: exit $rc, not $want; stderr:"; cat "$err"; fail=1; }
}

# is FILE WHAT TEXT: FILE holds exactly the line TEXT
is() {
  printf '%s\n' "$3" | cmp -s - "$1" || { echo "$2: expected exactly '$3', got:"; cat "$1"; fail=1; }
}

empty() {
  [ ! -s "$1" ] || { echo "$2: expected nothing, got:"; cat "$1"; fail=1; }
}

for h in --help -h; do
  run "$h" 0 "$h"
  empty "$err" "$h stderr"
  head -n 1 "$out" | grep -q '^usage: tiltwin-reproduce ' || { echo "$h: no usage line"; cat "$out"; fail=1; }
  for opt in --out --scenarios --quick --no-plots --tyre --hump-height --calibrate --help --version; do
    grep -q -- "$opt" "$out" || { echo "$h: usage does not name $opt"; fail=1; }
  done
done

run --version 0 --version
is "$out" "--version stdout" "tiltwin-reproduce $version"
empty "$err" "--version stderr"

# bad LINE ARGS...: exit 2, exactly LINE on stderr, nothing on stdout
bad() {
  line=$1; shift
  run "$*" 2 "$@"
  is "$err" "$* stderr" "$line"
  empty "$out" "$* stdout"
}
bad "tiltwin-reproduce: unknown option '--bogus'" --bogus
bad "tiltwin-reproduce: unknown option '--bogus'" --quick --bogus=1
bad "tiltwin-reproduce: unknown option '-x'" -x
bad "tiltwin-reproduce: option '--out' needs a value" --out
bad "tiltwin-reproduce: option '--scenarios' needs a value" --quick --scenarios
bad "tiltwin-reproduce: option '--out' needs a value" --out ""
bad "tiltwin-reproduce: option '--scenarios' needs a value" --scenarios=
bad "tiltwin-reproduce: unexpected argument 'extra' (see --help)" --quick extra
bad "tiltwin-reproduce: --tyre: 'soft' is not stick or adams" --tyre soft
bad "tiltwin-reproduce: --hump-height: '0.9' is not a number in [0.05, 0.6]" --hump-height 0.9
bad "tiltwin-reproduce: --calibrate fits the hump's height: give it or --hump-height, not both" \
  --calibrate --hump-height 0.3
# --scenarios=DIR takes DIR as the value: the missing folder is the error
bad "tiltwin-reproduce: $work/none/paper_obstacle.json: field '(file)': cannot open $work/none/paper_obstacle.json" \
  --quick --scenarios="$work/none"

exit $fail
