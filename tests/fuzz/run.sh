#!/bin/sh
# run.sh BIN NAME SEEDS WORK: fuzzes with the libFuzzer target BIN for
# $FUZZ_SECONDS (default 3) from the seed corpus SEEDS (read only); what it
# finds goes to WORK/corpus, a crashing, leaking or slow (> 10 s) input to
# WORK/crash-*, leak-* or timeout-*, the whole output to WORK/fuzz.log.
# Prints one line (runs, runs/s, coverage), also into WORK/summary.txt; exit
# status 1 on any finding.
set -u
bin=$1 name=$2 seeds=$3 work=$4
secs=${FUZZ_SECONDS:-3}
mkdir -p "$work/corpus" || exit 2
log=$work/fuzz.log
"$bin" -max_total_time="$secs" -timeout=10 -close_fd_mask=3 -print_final_stats=1 \
  -artifact_prefix="$work/" "$work/corpus" "$seeds" >"$log" 2>&1
status=$?
# (the log holds raw input bytes: grep -a)
runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
cov=$(grep -ao 'cov: [0-9]* ft: [0-9]* corp: [0-9]*' "$log" | tail -n 1)
if [ "$status" -ne 0 ]; then
  tail -n 60 "$log"
  echo "fuzz $name: FAILED (status $status) after ${runs:-?} runs; the input is in $work/" | tee "$work/summary.txt"
  exit 1
fi
echo "fuzz $name: ${runs:-?} runs in $secs s (${rate:-?}/s), $cov" | tee "$work/summary.txt"
