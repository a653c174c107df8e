#!/bin/sh
# tiltwin-twin batches its estimate writes by default (Internal/WriteBatch:
# each worker flushes after every batch it takes) and --no-write-batch turns
# that off; read back from the configuration Cyclone itself parsed (its trace,
# category config). Each twin runs 0.3 s on its own domain.
# usage: test_twin_write_batch.sh TWIN DOMAIN WORKDIR
set -u
twin=$1 dom=$2 work=$3
rm -rf "$work" && mkdir -p "$work" || exit 1
fails=0
# expect NAME VALUE [TWIN ARGS...]: Cyclone's configured WriteBatch is VALUE
expect() {
  name=$1 want=$2
  shift 2
  "$twin" --domain "$dom" --dds-tag "write-batch-$$" --duration 0.3 --dds-trace "$work/$name.log" "$@" \
    >"$work/$name.out" 2>"$work/$name.err"
  rc=$?
  got=$(sed -n 's|.*config: Domain/Internal/WriteBatch/#text: \([a-z]*\).*|\1|p' "$work/$name.log" | tail -n 1)
  if [ "$rc" -eq 0 ] && [ "$got" = "$want" ]; then
    echo "ok: $name: WriteBatch $got"
  else
    echo "FAIL: $name: exit $rc, WriteBatch '${got:-not in the trace}', expected $want"
    fails=$((fails + 1))
  fi
}
expect default true
expect no-write-batch false --no-write-batch
exit "$fails"
