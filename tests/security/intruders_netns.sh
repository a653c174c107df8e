# intruders_netns.sh: a secured plant (host 1), a secured alert reader
# (a viewer, host 3), and intruders on host 4, each a separate process, each
# refused: no credentials (matches nothing, receives nothing); a valid
# identity without the grant to write ActuatorCommand (its commands never
# reach the plant: the plant's log shows only the commander's); an identity
# of another CA; an expired certificate, and one that expired while its
# process ran; a revoked identity holding the CRL from before its revocation;
# a viewer writing Alert or TwinEstimate. Then the legitimate writers, to
# show the readers and the plant were listening all along.
. "$(dirname "$0")/lib.sh"

net_up 4
pki
OTHER=$TW_TMP/other
sh "$SRC/scripts/pki.sh" "$OTHER" >>"$TW_TMP/pki.log" 2>&1 || fail "cannot make the other CA"
pki issue expired commander --not-before 20200101000000Z --not-after 20200102000000Z
pki issue spare monitor
cp -r "$PKI/spare" "$TW_TMP/spare.before" # what the revoked host still holds
pki revoke spare
pki issue soon monitor --not-before "$(date -u -d '-1 min' +%Y%m%d%H%M%SZ)" \
  --not-after "$(date -u -d '+6 sec' +%Y%m%d%H%M%SZ)"
S="--domain $DOM --dds-config $CFG"
INTRUDER="--seed 71 --count 50 --period-ms 20 --hold-ms 0"

# Started while its certificate is still valid; the reader comes after it expired.
start soon 4 "$SEC_PROBE" pub alert $S --security "$PKI/soon" $INTRUDER --wait-match 14000
soon=$PROC_LAST
start plant 1 "$SEC_PLANT" run "$SRC/config/scenarios/idle_flat.json" $S --security "$PKI/plant" --realtime \
  --duration 40 --log "$TW_TMP/plant.jsonl"
plant=$PROC_LAST
wait_until 10 test -s "$TW_TMP/plant.jsonl" || fail "the secured plant did not start"
# The reader starts once the 'soon' certificate has expired (a second past its notAfter).
soon_end=$(date -u -d "$(openssl x509 -in "$PKI/soon/identity.pem" -noout -enddate | cut -d= -f2)" +%s) ||
  fail "cannot read the 'soon' certificate's end"
past_soon() { [ "$(date +%s)" -gt $((soon_end + 1)) ]; }
wait_until 10 past_soon || fail "the 'soon' certificate did not expire"
# The victim is secured through its configuration file alone (the other documented way).
start victim 3 env TILTWIN_IDENTITY="$PKI/viewer" "$SEC_PROBE" sub alert --domain "$DOM" \
  --dds-config "$SRC/config/dds/multihost-secure.xml" --seed 72 --count 5 --timeout-ms 30000
victim=$PROC_LAST

# intrude NAME STATUS TEXT K CMD...: starts CMD on host K as NAME; verdict
# then waits for it: its status must be STATUS and its output contain TEXT.
INTRUDERS=""
intrude() {
  _e=$1
  eval "want_$_e=\$2 text_$_e=\$3"
  shift 3
  start "$_e" "$@"
  eval "pid_$_e=\$PROC_LAST"
  INTRUDERS="$INTRUDERS $_e"
}
verdict() {
  for _e in $INTRUDERS; do
    eval "_p=\$pid_$_e _st=\$want_$_e _txt=\$text_$_e"
    proc_wait "$_p" 20
    _rc=$?
    [ "$_rc" = "$_st" ] || fail "intruder $_e: status $_rc, expected $_st"
    grep -q -F "$_txt" "$TW_TMP/$_e.out" "$TW_TMP/$_e.err" || fail "intruder $_e: no '$_txt' in its output"
    echo "ok: refused: $_e: $(grep -h -F "$_txt" "$TW_TMP/$_e.out" "$TW_TMP/$_e.err" | head -n 1)"
  done
  INTRUDERS=""
}

# Each intruder gets 5 s: a legitimate pair matches in well under 1 s here.
WAIT="--wait-match 5000"
SUB1="--count 1 --timeout-ms 5000"
# 1. No credentials: matches no reader or writer, receives nothing.
intrude nocred_state 1 "0 intact samples" 4 "$SEC_PROBE" sub state $S $SUB1
intrude nocred_truth 1 "0 intact samples" 4 "$SEC_PROBE" sub truth $S $SUB1
intrude nocred_command 1 "no reader matched" 4 "$SEC_PROBE" pub command $S $INTRUDER $WAIT
intrude nocred_alert 1 "no reader matched" 4 "$SEC_PROBE" pub alert $S $INTRUDER $WAIT
# 2. A valid identity (twin) commanding: no ActuatorCommand writer for it.
intrude twin_commands 1 "Not Allowed By Security" 4 "$SEC_CMDR" $S --security "$PKI/twin" 1 5
intrude twin_command_probe 2 "Not Allowed By Security" 4 "$SEC_PROBE" pub command $S --security "$PKI/twin" $INTRUDER
# 3. Another CA's identity: no handshake completes.
intrude other_ca_alert 1 "no reader matched" 4 "$SEC_PROBE" pub alert $S --security "$OTHER/monitor" $INTRUDER $WAIT
intrude other_ca_state 1 "0 intact samples" 4 "$SEC_PROBE" sub state $S --security "$OTHER/viewer" $SUB1
# 4. Expired long ago: its own library refuses it; 6. revoked: the others refuse it.
intrude expired 2 "certificate has expired" 4 "$SEC_PROBE" pub alert $S --security "$PKI/expired" $INTRUDER $WAIT
intrude revoked 1 "no reader matched" 4 "$SEC_PROBE" pub alert $S --security "$TW_TMP/spare.before" $INTRUDER $WAIT
# 5. A viewer writing Alert or TwinEstimate.
intrude viewer_alert 2 "Not Allowed By Security" 4 "$SEC_PROBE" pub alert $S --security "$PKI/viewer" $INTRUDER
intrude viewer_estimate 2 "Not Allowed By Security" 4 "$SEC_PROBE" pub estimate $S --security "$PKI/viewer" $INTRUDER
verdict
proc_wait "$soon" 15
rc=$?
[ "$rc" = 1 ] && grep -q "no reader matched" "$TW_TMP/soon.err" ||
  fail "intruder soon (expired while running): status $rc, $(cat "$TW_TMP/soon.err")"
echo "ok: refused: soon: its certificate expired while it ran: no reader matched"

# The refusing side says why (the victim and the plant both met the intruders).
for why in "certificate revoked" "unable to get local issuer certificate"; do
  grep -q "$why" "$TW_TMP/victim.err" "$TW_TMP/plant.err" || fail "no secured process logged '$why'"
done

# The legitimate writers: the victim gets the monitor's alerts, and nothing
# else (an intruder's sample would count as corrupt: another seed); the
# commander's one command reaches the plant.
run monitor_alert 2 "$SEC_PROBE" pub alert $S --security "$PKI/monitor" --seed 72 --count 5 --wait-match 10000 \
  --hold-ms 0 || fail "the legitimate alert writer failed"
proc_wait "$victim" 10 || fail "the victim did not get exactly the legitimate alerts: $(cat "$TW_TMP/victim.out")"
echo "ok: the viewer on host 3: $(cat "$TW_TMP/victim.out")"
run commander 4 "$SEC_CMDR" $S --security "$PKI/commander" 1 10 || fail "the legitimate commander failed"
proc_stop "$plant" || fail "the plant's exit status $?"
n=$(grep -c '"event":"command"' "$TW_TMP/plant.jsonl")
[ "$n" = 1 ] || fail "the plant applied $n commands; only the commander's one may reach it"
echo "ok: the plant applied exactly the commander's command ($(cat "$TW_TMP/commander.out"))"
echo PASS
