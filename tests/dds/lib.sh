# lib.sh: shared helpers of the tests/dds shell drivers: process bookkeeping,
# bounded waits, and cleanup (by pid) on every exit path.
# Drivers are called as: sh DRIVER.sh PROBE DOMAIN SOURCE_DIR
# and source this file; it sets PROBE, DOM, SRC, TW_TMP and TILTWIN_DDS_TAG.
set -u
PROBE=$1
DOM=$2
SRC=$3
TW_PIDS=""
TW_EXTRA_CLEANUP=""
TW_TMP=$(mktemp -d "${TMPDIR:-/tmp}/twdds.XXXXXX") || exit 2
# The domain id alone does not isolate this run: another build tree's tests
# (another checkout, a parallel CI job) number their domains the same way. A
# discovery tag unique to this run (pid) does: participants with different
# tags never match. Every probe picks it up through tw_dds_opts_default().
TILTWIN_DDS_TAG=twdds-$$
export TILTWIN_DDS_TAG

tw_cleanup() {
  for p in $TW_PIDS; do kill -TERM "$p" 2>/dev/null; done
  sleep 0.1
  for p in $TW_PIDS; do kill -KILL "$p" 2>/dev/null; done
  wait 2>/dev/null
  if [ -n "$TW_EXTRA_CLEANUP" ]; then $TW_EXTRA_CLEANUP; fi
  rm -rf "$TW_TMP"
}
trap 'tw_cleanup' EXIT
trap 'exit 1' INT TERM HUP

# tw_start CMD...: runs CMD in the background, records its pid in TW_LAST.
tw_start() {
  "$@" &
  TW_LAST=$!
  TW_PIDS="$TW_PIDS $TW_LAST"
}

# tw_alive PID: true while PID runs (a zombie counts as finished).
tw_alive() {
  [ -r "/proc/$1/stat" ] || return 1
  case "$(sed 's/^.*) //' "/proc/$1/stat" 2>/dev/null | cut -c1)" in
  Z | X | "") return 1 ;;
  esac
  return 0
}

# tw_wait PID SECONDS: waits for PID to exit; returns its status, or 124 after
# killing it when it is still running after SECONDS.
tw_wait() {
  n=0
  while tw_alive "$1"; do
    n=$((n + 1))
    if [ "$n" -gt $(($2 * 20)) ]; then
      echo "timeout: process $1 still running after $2 s, killed" >&2
      kill -KILL "$1" 2>/dev/null
      wait "$1" 2>/dev/null
      return 124
    fi
    sleep 0.05
  done
  wait "$1"
}

# tw_wait_file FILE SECONDS PID: waits until FILE exists while PID runs.
tw_wait_file() {
  n=0
  while [ ! -e "$1" ]; do
    tw_alive "$3" || { echo "process $3 ended before creating $1" >&2; return 1; }
    n=$((n + 1))
    [ "$n" -gt $(($2 * 20)) ] && { echo "timeout waiting for $1" >&2; return 1; }
    sleep 0.05
  done
}

# tw_stop PID: asks PID to finish (SIGTERM), waits up to 5 s, returns its status.
tw_stop() {
  kill -TERM "$1" 2>/dev/null
  tw_wait "$1" 5
}

TW_TOPICS="state truth command estimate alert"
