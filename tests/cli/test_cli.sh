#!/bin/sh
# test_cli.sh: the command-line convention of every program: --help prints a
# usage line on stdout (nothing on stderr) and exits 0; --version prints
# exactly "PROG VERSION" and exits 0; an unknown option, a missing value and a
# malformed value each exit 2 with exactly one line on stderr naming them;
# with a sub-command, a missing or unknown one too, and "PROG CMD --help".
# usage: test_cli.sh VERSION "PATH|ARGS|OPTION|BAD ARGS..." ... (see CMakeLists.txt)
set -uf
version=$1
shift
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0

fail() {
  echo "FAIL: $*"
  fails=$((fails + 1))
}

# run CMD...: runs it with stdout and stderr into $tmp/out, $tmp/err; status
# in rc. A program that takes a bad command line for a good one would run on:
# it is stopped after 10 s (status 124).
run() {
  timeout 10 "$@" >"$tmp/out" 2>"$tmp/err" </dev/null
  rc=$?
}

# answers WHAT CMD...: status 0, a usage line on stdout, nothing on stderr.
answers_usage() {
  what=$1
  shift
  run "$@"
  if [ "$rc" -ne 0 ] || ! grep -q '^usage: ' "$tmp/out" || [ -s "$tmp/err" ]; then
    fail "$what: status $rc, stdout: $(head -c 200 "$tmp/out"), stderr: $(head -c 200 "$tmp/err")"
  else
    echo "ok: $what: $(head -n 1 "$tmp/out")"
  fi
}

# refuses WHAT WORDS CMD...: status 2, nothing on stdout, exactly one line on
# stderr, starting with the program's name and holding every word of WORDS.
refuses() {
  what=$1 words=$2
  shift 2
  run "$@"
  line=$(cat "$tmp/err")
  ok=1
  [ "$rc" -eq 2 ] && [ ! -s "$tmp/out" ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] || ok=0
  case $line in "$name: "*) ;; *) ok=0 ;; esac
  for w in $words; do
    case $line in *"$w"*) ;; *) ok=0 ;; esac
  done
  if [ "$ok" -eq 1 ]; then
    echo "ok: $what: $line"
  else
    fail "$what: status $rc, stdout: $(head -c 200 "$tmp/out"), stderr: $(head -c 300 "$tmp/err") (wanted one line naming: $words)"
  fi
}

# check_program "PATH|ARGS|OPTION|BAD ARGS|BAD ARGS...": every check on one program.
check_program() {
  IFS='|'
  # shellcheck disable=SC2086 # split the specification at '|'
  set -- $1
  unset IFS
  prog=$1 args=${2-} option=${3-}
  shift $(($# < 3 ? $# : 3)) # trailing empty fields are not split off
  name=$(basename "$prog")
  answers_usage "$name --help" "$prog" --help
  run "$prog" --version
  if [ "$rc" -ne 0 ] || [ "$(cat "$tmp/out")" != "$name $version" ] || [ -s "$tmp/err" ]; then
    fail "$name --version: status $rc, stdout '$(cat "$tmp/out")' (wanted '$name $version'), stderr: $(cat "$tmp/err")"
  else
    echo "ok: $name --version: $(cat "$tmp/out")"
  fi
  if [ -n "$args" ]; then
    # shellcheck disable=SC2086 # args: the words before the options
    answers_usage "$name $args --help" "$prog" $args --help
    refuses "$name without a sub-command" "" "$prog"
    refuses "$name with an unknown sub-command" "no-such-command" "$prog" no-such-command
  fi
  # shellcheck disable=SC2086
  refuses "$name: unknown option" "--no-such-option" "$prog" $args --no-such-option
  if [ -n "$option" ]; then
    # shellcheck disable=SC2086
    refuses "$name: missing value" "$option" "$prog" $args "$option"
  fi
  for bad in "$@"; do
    # shellcheck disable=SC2086 # bad: an option and its malformed value
    refuses "$name: malformed value" "$bad" "$prog" $args $bad
  done
}

[ $# -ge 1 ] || { echo "usage: test_cli.sh VERSION PROGRAM_SPEC..." >&2; exit 2; }
for spec in "$@"; do
  check_program "$spec"
done
[ "$fails" -eq 0 ] && echo PASS
exit "$fails"
