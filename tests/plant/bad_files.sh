#!/bin/sh
# Bad scenario files and arguments: tiltwin-plant exits 2 with one line naming the file, field and problem.
# usage: bad_files.sh PLANT BAD_DIR
set -u
plant=$1 dir=$2 fails=0
check() { # what expected_rc expected_text command...
  what=$1 want=$2 text=$3; shift 3
  err=$("$@" 2>&1 >/dev/null); rc=$?
  if [ "$rc" -ne "$want" ] || ! printf '%s' "$err" | grep -qF -- "$text"; then
    echo "FAIL $what: exit $rc, message: $err"; fails=$((fails + 1))
  else
    echo "ok   $what: $err"
  fi
}
while IFS='|' read -r file text; do
  [ -n "$file" ] || continue
  check "$file" 2 "$text" "$plant" run "$dir/$file" --no-dds --fast
  check "$file names the file" 2 "$file" "$plant" run "$dir/$file" --no-dds --fast
done < "$dir/expect.txt"
# Every bad file has its expected message (not_a_chassis.json is a chassis file another one names).
for f in "$dir"/*.json; do
  name=$(basename "$f")
  [ "$name" = not_a_chassis.json ] || grep -q "^$name|" "$dir/expect.txt" ||
    { echo "FAIL $name: no line in expect.txt"; fails=$((fails + 1)); }
done
good=$dir/../../../config/scenarios/idle_flat.json
check "no arguments" 2 "usage" "$plant"
check "unknown option" 2 "unknown option '--bogus'" "$plant" run "$good" --no-dds --bogus
check "bad rate" 2 "--rate" "$plant" run "$good" --no-dds --rate 7000
check "rate not a divisor" 2 "--rate 300" "$plant" run "$good" --no-dds --fast --rate 300
check "bad fleet" 2 "--fleet" "$plant" run "$good" --no-dds --fleet 0
check "bad seed" 2 "--seed" "$plant" run "$good" --no-dds --seed -3
check "bad domain" 2 "domain" "$plant" run "$good" --domain 999
check "log not writable" 2 "cannot open the log" "$plant" run "$good" --no-dds --fast --log /nonexistent/dir/x.jsonl
check "missing scenario" 2 "cannot open" "$plant" run "$dir/nothing_here.json" --no-dds
[ "$fails" -eq 0 ]
