# bench/lib.sh: the process bookkeeping the benchmark scripts share (sourced):
# PIDS holds every process a script started; stop_all stops them (the
# scripts' EXIT trap), stop_pid one of them; cpu_of reads a process's CPU.
PIDS=""

# Stops every process in PIDS and waits for them.
stop_all() {
  for p in $PIDS; do kill -TERM "$p" 2>/dev/null; done
  for p in $PIDS; do wait "$p" 2>/dev/null; done
  PIDS=""
}

# Stops one process by pid, waits for it, and forgets it.
stop_pid() {
  kill -TERM "$1" 2>/dev/null
  wait "$1" 2>/dev/null
  PIDS=$(echo " $PIDS " | sed "s/ $1 / /")
}

# CPU seconds (user + system) a running process has used (0 once it is gone).
cpu_of() {
  awk -v hz="$(getconf CLK_TCK)" '{ sub(/^.*\) /, ""); print ($12 + $13) / hz }' "/proc/$1/stat" 2>/dev/null || echo 0
}
