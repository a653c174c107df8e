# lib.sh: shared helpers of the tests/monitor shell drivers: a fresh work dir
# ($WORK, set by the driver before it sources this file), a DDS tag unique to
# this run, cleanup by pid on every exit path (tests/lib/proc.sh:
# proc_start/proc_stop/proc_kill...), the failure report, and polling for
# matching lines of the monitor's output.
set -u
. "$(dirname "$0")/../lib/proc.sh"
rm -rf "$WORK" && mkdir -p "$WORK" || exit 1
# The domain id alone does not isolate this run (another build tree numbers
# its test domains the same way); a discovery tag unique to this run does.
# Every process picks it up through tw_dds_opts_default().
TILTWIN_DDS_TAG=twmon-$$
export TILTWIN_DDS_TAG
trap 'proc_cleanup' EXIT
trap 'exit 1' INT TERM

# fail MESSAGE: prints it and every output and log of the run, exits 1.
fail() {
  echo "FAIL: $*"
  for f in "$WORK"/*.out "$WORK"/*.err "$WORK"/*.jsonl; do [ -f "$f" ] && { echo "--- $f"; cat "$f"; }; done
  exit 1
}

# matching FILE PATTERN...: the number of lines of FILE that match every
# PATTERN (grep -e); 0 when FILE does not exist yet.
matching() {
  f=$1
  shift
  out=$(cat "$f" 2>/dev/null)
  for pat in "$@"; do out=$(printf '%s\n' "$out" | grep -e "$pat"); done
  printf '%s\n' "$out" | grep -c .
}

# wait_n SECONDS N FILE PATTERN...: polls (every 50 ms: fine enough for the
# latencies the drivers print, light on a loaded machine) until FILE has at
# least N lines matching every PATTERN; 1 when SECONDS pass first.
wait_n() {
  t=$1 n=$2
  shift 2
  i=0
  while [ "$i" -lt $((t * 20)) ]; do
    [ "$(matching "$@")" -ge "$n" ] && return 0
    sleep 0.05
    i=$((i + 1))
  done
  return 1
}
