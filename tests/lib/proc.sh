# proc.sh: process bookkeeping shared by the shell test drivers (tests/dds,
# tests/system, tests/monitor): start in the background and record the pid,
# bounded waits, stop/kill by pid, and a cleanup that ends every process still
# recorded. Source it; it defines only proc_* names (its working variables are
# _proc_* so that it never overwrites a driver's own).
PROC_PIDS=""
PROC_LAST=""

# proc_start CMD...: runs CMD in the background (with the caller's redirections),
# records its pid in PROC_PIDS and in PROC_LAST.
proc_start() {
  "$@" &
  PROC_LAST=$!
  PROC_PIDS="$PROC_PIDS $PROC_LAST"
}

# proc_forget PID: takes PID off the list (after it has been reaped, so that a
# later cleanup never signals a reused pid).
proc_forget() {
  _proc_rest=""
  for _proc_p in $PROC_PIDS; do
    [ "$_proc_p" = "$1" ] || _proc_rest="$_proc_rest $_proc_p"
  done
  PROC_PIDS=$_proc_rest
}

# proc_alive PID: true while PID runs (a zombie counts as finished).
proc_alive() {
  [ -r "/proc/$1/stat" ] || return 1
  case "$(sed 's/^.*) //' "/proc/$1/stat" 2>/dev/null | cut -c1)" in
  Z | X | "") return 1 ;;
  esac
  return 0
}

# proc_wait PID SECONDS: waits for PID to exit and reaps it; returns its exit
# status, or 124 after killing it when it still runs after SECONDS.
proc_wait() {
  _proc_n=0
  while proc_alive "$1"; do
    _proc_n=$((_proc_n + 1))
    if [ "$_proc_n" -gt $(($2 * 20)) ]; then
      echo "timeout: process $1 still running after $2 s, killed" >&2
      proc_kill "$1"
      return 124
    fi
    sleep 0.05
  done
  wait "$1"
  _proc_rc=$?
  proc_forget "$1"
  return $_proc_rc
}

# proc_stop PID: asks PID to finish (SIGTERM), waits up to 5 s; returns its
# exit status (124 when it had to be killed).
proc_stop() {
  kill -TERM "$1" 2>/dev/null
  proc_wait "$1" 5
}

# proc_kill PID: SIGKILL (a crash) and reap; always true.
proc_kill() {
  kill -KILL "$1" 2>/dev/null
  wait "$1" 2>/dev/null
  proc_forget "$1"
  return 0
}

# proc_cleanup: SIGTERM to every recorded process, 0.1 s to finish, then
# SIGKILL to what is left, and reaps them all. For the drivers' EXIT traps.
proc_cleanup() {
  [ -n "$PROC_PIDS" ] || return 0
  for _proc_p in $PROC_PIDS; do kill -TERM "$_proc_p" 2>/dev/null; done
  sleep 0.1
  for _proc_p in $PROC_PIDS; do kill -KILL "$_proc_p" 2>/dev/null; done
  wait 2>/dev/null
  PROC_PIDS=""
  return 0
}

# wait_until SECONDS CMD...: polls CMD every 50 ms until it succeeds; 1 on timeout.
wait_until() {
  _wu_t=$1
  shift
  _wu_n=0
  until "$@"; do
    _wu_n=$((_wu_n + 1))
    [ "$_wu_n" -gt $((_wu_t * 20)) ] && return 1
    sleep 0.05
  done
  return 0
}
