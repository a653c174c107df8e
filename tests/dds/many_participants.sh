# many_participants.sh: the default configuration has room for many processes
# on one host (the issue asks for at least 32; Cyclone's own default of
# MaxAutoParticipantIndex 9 stops at about ten with "Failed to find a free
# participant index"). One writer and 40 reader processes, each its own
# participant, all on the built-in loopback default; every reader must get 20
# intact samples.
. "$(dirname "$0")/lib.sh"
unset CYCLONEDDS_URI
N=40
subs=""
i=0
while [ "$i" -lt "$N" ]; do
  proc_start "$PROBE" sub state --domain "$DOM" --seed 71 --count 20 --timeout-ms 30000 >"$TW_TMP/sub$i.out"
  subs="$subs $PROC_LAST"
  i=$((i + 1))
done
proc_start "$PROBE" pub state --domain "$DOM" --seed 71 --count 0 --period-ms 5
pub=$PROC_LAST
ok=0
for s in $subs; do
  proc_wait "$s" 40 && ok=$((ok + 1))
done
proc_stop "$pub" || { echo "FAIL: publisher failed"; exit 1; }
echo "$ok of $N reader processes (plus one writer) got every field of 20 samples intact"
[ "$ok" = "$N" ] || { cat "$TW_TMP"/sub*.out | grep -v " 0 corrupt" | head -5; exit 1; }
