# lib.sh: shared helpers of the tests/dds shell drivers: arguments, a scratch
# dir, a DDS tag unique to this run, and cleanup (by pid, through
# tests/lib/proc.sh: proc_start/proc_wait/proc_stop...) on every exit path.
# Drivers are called as: sh DRIVER.sh PROBE DOMAIN SOURCE_DIR
# and source this file; it sets PROBE, DOM, SRC, TW_TMP and TILTWIN_DDS_TAG.
set -u
. "$(dirname "$0")/../lib/proc.sh"
PROBE=$1
DOM=$2
SRC=$3
TW_EXTRA_CLEANUP=""
TW_TMP=$(mktemp -d "${TMPDIR:-/tmp}/twdds.XXXXXX") || exit 2
# The domain id alone does not isolate this run: another build tree's tests
# (another checkout, a parallel CI job) number their domains the same way. A
# discovery tag unique to this run (pid) does: participants with different
# tags never match. Every probe picks it up through tw_dds_opts_default().
TILTWIN_DDS_TAG=twdds-$$
export TILTWIN_DDS_TAG

tw_cleanup() {
  proc_cleanup
  if [ -n "$TW_EXTRA_CLEANUP" ]; then $TW_EXTRA_CLEANUP; fi
  rm -rf "$TW_TMP"
}
trap 'tw_cleanup' EXIT
trap 'exit 1' INT TERM HUP

# tw_wait_file FILE SECONDS PID: waits until FILE exists while PID runs.
tw_wait_file() {
  n=0
  while [ ! -e "$1" ]; do
    proc_alive "$3" || { echo "process $3 ended before creating $1" >&2; return 1; }
    n=$((n + 1))
    [ "$n" -gt $(($2 * 20)) ] && { echo "timeout waiting for $1" >&2; return 1; }
    sleep 0.05
  done
}

TW_TOPICS="state truth command estimate alert"
