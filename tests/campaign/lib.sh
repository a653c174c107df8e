# lib.sh: what the campaign test drivers share: failures counted, a cell of
# runs.csv by run and column name, bounds checks, and a spec refused before
# anything runs. Source it after setting prog (the campaign) and tmp.
fails=0

fail() {
  echo "FAIL: $*"
  fails=$((fails + 1))
}

# get CSV RUN COLUMN: the value of COLUMN (by header name) in the row of run RUN.
get() {
  awk -F, -v run="$2" -v col="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == col) c = i; next }
    $1 == run { print $c }' "$1"
}

# within X LO HI: LO <= X <= HI (X not empty).
within() {
  [ -n "$1" ] && awk -v x="$1" -v lo="$2" -v hi="$3" 'BEGIN { exit !(x >= lo && x <= hi) }'
}

# check WHAT X LO HI
check() {
  if within "$2" "$3" "$4"; then echo "ok: $1: $2"; else fail "$1: '$2' not in [$3, $4]"; fi
}

# is WHAT X WANT: X is exactly WANT.
is() {
  if [ "$2" = "$3" ]; then echo "ok: $1: '$2'"; else fail "$1: '$2', not '$3'"; fi
}

# refused NAME FIELD-REGEX SPEC-FILE [ARGS...]: the campaign refuses the spec
# with status 2 and one line naming the field, before anything runs (no output folder).
refused() {
  _name=$1 _field=$2 _spec=$3
  shift 3
  "$prog" "$_spec" --out "$tmp/out-$_name" "$@" >"$tmp/out" 2>"$tmp/err"
  _rc=$?
  if [ "$_rc" -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q "^tiltwin-campaign: .*$_field" "$tmp/err" &&
    [ ! -e "$tmp/out-$_name" ] && [ ! -s "$tmp/out" ]; then
    echo "ok: $_name refused: $(cat "$tmp/err")"
  else
    fail "$_name: status $_rc, stderr: $(head -c 300 "$tmp/err"), output folder $(ls -d "$tmp/out-$_name" 2>/dev/null)"
  fi
}

# finish: the verdict as exit status.
finish() {
  [ "$fails" -eq 0 ] || {
    echo "$fails check(s) failed"
    exit 1
  }
  echo "all passed"
}
