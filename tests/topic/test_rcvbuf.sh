#!/bin/sh
# The recorder's receive path (docs/topic.md, "Speed"): its UDP sockets get
# the 64 MiB receive buffer it asks for, as far as net.core.rmem_max lets
# them (Linux grants twice the request), where a program that asks nothing
# gets Cyclone's 1 MiB; it says when rmem_max caps it; and a burst of 2000
# states written as fast as tw_probe can (state k has seq k) is in the file
# without a gap and up to the last, with no datagram dropped by the kernel
# (Cyclone's default buffer holds 1638 such datagrams), when a SIGTERM
# follows as soon as the sockets' queues are empty. Only the first states
# may be missing: the writer starts when it has matched the recorder, which
# may not have discovered the writer yet (docs/topic.md, "Limits").
. "$(dirname "$0")/lib.sh"
command -v ss >/dev/null || { echo "FAIL: ss is missing (Debian package iproute2)"; exit 1; }
REC=$WORK/burst.db
WANT=67108864 # bytes: TWTP_RCVBUF_BYTES in tools/topic/twtp_record.c
DEFAULT=1048576 # bytes: Cyclone's request when nothing is configured
N=2000
HEAD_MAX=200 # states at the start the recorder may miss while it discovers the writer
rmem_max=$(cat /proc/sys/net/core/rmem_max)
min() { [ "$1" -lt "$2" ] && echo "$1" || echo "$2"; }

# skmem FIELD PID: that field of every UDP socket of PID, one a line.
skmem() {
  ss -uamp | awk -v p="pid=$2," -v f="$1" 'index($0, p) { want = 1; next }
    want { if (match($0, "[(,]" f "[0-9]+")) print substr($0, RSTART + 1 + length(f), RLENGTH - 1 - length(f)); want = 0 }'
}
has_sockets() { [ "$(skmem rb "$1" | wc -l)" -ge 2 ]; }
queues_empty() { [ "$(skmem r "$1" | awk '{ n += $1 } END { print n + 0 }')" = 0 ]; }

start rec "$TOPIC" record --out "$REC" tiltwin/ChassisState $DDS
REC_PID=$PROC_LAST
start sub "$TP_PROBE" sub state --timeout-ms 30000 $DDS
SUB_PID=$PROC_LAST
wait_until 10 has_sockets "$REC_PID" || fail "the recorder has no UDP sockets after 10 s"
wait_until 10 has_sockets "$SUB_PID" || fail "tw_probe has no UDP sockets after 10 s"
rec_rb=$(skmem rb "$REC_PID" | sort -u)
sub_rb=$(skmem rb "$SUB_PID" | sort -u)
echo "rmem_max $rmem_max B: the recorder's sockets have $rec_rb B of receive buffer, tw_probe's $sub_rb B"
[ "$rec_rb" = $((2 * $(min "$rmem_max" $WANT))) ] || fail "the recorder's buffer is not 2 x min(rmem_max, $WANT)"
[ "$sub_rb" = $((2 * $(min "$rmem_max" $DEFAULT))) ] || fail "tw_probe's buffer is not Cyclone's default"
if [ "$rmem_max" -lt $WANT ]; then
  grep -q "net.core.rmem_max is $rmem_max B" "$WORK/rec.err" || fail "the recorder did not say that rmem_max caps it"
else
  ! grep -q "rmem_max" "$WORK/rec.err" || fail "the recorder complained about an rmem_max that suffices"
fi
proc_stop "$SUB_PID"

# the writer stays 1 s after its burst (a writer deleted at once may not
# have sent its tail on a loaded machine), the recorder 0.5 s after its
# sockets are empty (its 10 ms drain and last commit)
"$TP_PROBE" pub state --count $N --period-ms 0 --wait-match 10000 --hold-ms 1000 $DDS >"$WORK/pub.out" 2>"$WORK/pub.err" ||
  fail "tw_probe pub failed (status $?)"
wait_until 10 queues_empty "$REC_PID" || fail "the recorder's sockets still hold datagrams 10 s after the burst"
sleep 0.5
drops=$(skmem d "$REC_PID" | awk '{ n += $1 } END { print n + 0 }')
proc_stop "$REC_PID" || fail "the recorder did not stop cleanly"
set -- $("$TOPIC" export "$REC" --jsonl | jq -s -r '[.[] | select(.kind == "sample") | .sample.seq] | "\(min) \(max) \(unique | length)"')
echo "burst of $N states, SIGTERM once received: seq $1 to $2 recorded ($3 states), $drops datagrams dropped by the kernel"
[ "$drops" = 0 ] || fail "the kernel dropped $drops datagrams at the recorder"
[ "$2" = $N ] || fail "the last state recorded is $2 of $N"
[ "$3" = $(($2 - $1 + 1)) ] || fail "states missing between seq $1 and $2"
[ "$1" -le $((HEAD_MAX + 1)) ] || fail "the first $(($1 - 1)) states missing (at most $HEAD_MAX)"
echo "PASS"
