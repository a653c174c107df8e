#!/bin/sh
# Bad input to tiltwin-topic: corrupt, truncated, foreign and newer-version
# files, a sample that is no valid CDR, an unknown topic: one line on stderr
# and exit status 2 each; and the bad recording played writes nothing to the
# domain (a recorder there gets no sample).
. "$(dirname "$0")/lib.sh"
GOOD=$WORK/good.db

# refused EXPECT CMD...: CMD exits 2 with one line on stderr containing EXPECT.
refused() {
  _want=$1
  shift
  "$@" >"$WORK/out" 2>"$WORK/err"
  _rc=$?
  [ "$_rc" -eq 2 ] || fail "'$*' exit status $_rc, not 2"
  [ "$(wc -l <"$WORK/err")" -eq 1 ] || fail "'$*' said $(wc -l <"$WORK/err") lines: $(cat "$WORK/err")"
  grep -q "$_want" "$WORK/err" || fail "'$*' said '$(cat "$WORK/err")', not '$_want'"
  echo "refused: $(cat "$WORK/err")"
}

start rec "$TOPIC" record --out "$GOOD" $DDS
REC_PID=$PROC_LAST
sleep 0.5
fleet good 1
sleep 0.3
proc_stop "$REC_PID" || fail "recorder exit status $?"
"$TOPIC" info "$GOOD" >/dev/null || fail "info of a good recording: exit status $?"
size=$(wc -c <"$GOOD")

head -c "$((size / 2))" "$GOOD" >"$WORK/truncated.db"
refused "truncated.db" "$TOPIC" info "$WORK/truncated.db"
cp "$GOOD" "$WORK/corrupt.db"
# Garbage over the pages after the first two (schema and header stay readable).
dd if=/dev/urandom of="$WORK/corrupt.db" bs=4096 seek=2 count=4 conv=notrunc 2>/dev/null
refused "corrupt.db" "$TOPIC" info "$WORK/corrupt.db"
head -c 100000 /dev/urandom >"$WORK/noise.db"
refused "noise.db" "$TOPIC" export "$WORK/noise.db" --jsonl
cp "$GOOD" "$WORK/newer.db"
sql "$WORK/newer.db" "PRAGMA user_version = 2"
refused "format version 2" "$TOPIC" info "$WORK/newer.db"
sql "$WORK/foreign.db" "CREATE TABLE messages (x); PRAGMA application_id = 42"
refused "no tiltwin-topic recording" "$TOPIC" info "$WORK/foreign.db"
refused "no such recording" "$TOPIC" info "$WORK/absent.db"
refused "unknown topic 'Bogus'" "$TOPIC" echo Bogus $DDS
refused "unknown topic 'tiltwin/Nope'" "$TOPIC" record --out "$WORK/x.db" tiltwin/Nope $DDS
refused "unknown topic 'Bogus'" "$TOPIC" play "$GOOD" --topics ChassisState,Bogus $DDS
refused "exists" "$TOPIC" record --out "$GOOD" $DDS

# A recording whose one sample is no CDR of its type: play refuses it before
# writing anything; a recorder on the domain meanwhile records nothing.
cp "$GOOD" "$WORK/badcdr.db"
last=$(sql "$WORK/badcdr.db" "SELECT max(id) FROM messages WHERE kind = 0")
sql "$WORK/badcdr.db" "UPDATE messages SET data = x'000900000400000001' WHERE id = $last"
start watch "$TOPIC" record --out "$WORK/watch.db" $DDS
WATCH_PID=$PROC_LAST
sleep 0.5
refused "message .* no valid sample" "$TOPIC" play "$WORK/badcdr.db" --wait-match 0 $DDS
refused "message .* no valid sample" "$TOPIC" export "$WORK/badcdr.db" --jsonl
# Cyclone 0.10.2's XCDR2 check passes a DHEADER that ends inside an array of
# doubles (docs/fuzzing.md): here 256, inside wheel_speed[4], the body cut
# there; the decoder must neither read behind the blob nor accept it.
cp "$GOOD" "$WORK/short.db"
first=$(sql "$WORK/short.db" "SELECT min(id) FROM messages WHERE topic = 'tiltwin/ChassisState' AND kind = 0")
sql "$WORK/short.db" "UPDATE messages SET data = substr(data, 1, 4) || x'00010000' || substr(data, 9, 256) WHERE id = $first"
refused "message .* no valid sample" "$TOPIC" export "$WORK/short.db" --jsonl
sleep 0.3
proc_stop "$WATCH_PID" || fail "watching recorder exit status $?"
[ "$(sql "$WORK/watch.db" "SELECT count(*) FROM messages")" -eq 0 ] || fail "the refused play wrote to the domain"
echo "PASS"
