#!/bin/sh
# The demo's closing summary from its output folder: alerts raised per kind
# (alerts.jsonl), the lead time of TIP_IMMINENT before each tip-over (the
# plant's truth in plant.jsonl: the first sample whose true static margin is
# negative, i.e. the CoM has crossed the tilt axis), and the twin's estimate
# error against the truth (the monitor's --validate summary).
set -eu
out=$1
num() { sed -n "s/.*\"$1\":\(-\{0,1\}[0-9.eE+-]*\).*/\1/p"; }

echo "alerts raised, by kind:"
for k in TIP_WARNING TIP_IMMINENT DIVERGENCE STALE_PLANT STALE_TWIN; do
  n=$(grep -c "\"kind\":\"$k\",[^}]*\"state\":\"RAISED\"" "$out/alerts.jsonl" 2>/dev/null || true)
  printf '  %-13s %s\n' "$k" "${n:-0}"
done

echo "tip-overs (truth) and the warning the twin gave:"
tipped=0
for v in $(grep '"type":"truth"' "$out/plant.jsonl" | num vehicle | sort -un); do
  tip=$(grep "\"type\":\"truth\",\"vehicle\":$v," "$out/plant.jsonl" |
        grep '"static_margin":-' | head -n 1 | num t_ns)
  [ -n "$tip" ] || continue
  tipped=$((tipped + 1))
  raise=$(grep "\"vehicle_id\":$v,[^}]*\"kind\":\"TIP_IMMINENT\",[^}]*\"state\":\"RAISED\"" "$out/alerts.jsonl" |
          num raise_t_ns | awk -v tip="$tip" '$1 <= tip' | tail -n 1)
  if [ -n "$raise" ]; then
    awk -v v="$v" -v t="$tip" -v r="$raise" 'BEGIN {
      printf "  vehicle %s: CoM over the axis at t = %.2f s; TIP_IMMINENT raised at %.2f s: lead time %.2f s\n",
             v, t / 1e9, r / 1e9, (t - r) / 1e9 }'
  else
    awk -v v="$v" -v t="$tip" 'BEGIN {
      printf "  vehicle %s: CoM over the axis at t = %.2f s; NO TIP_IMMINENT before it\n", v, t / 1e9 }'
  fi
done
[ "$tipped" -gt 0 ] || echo "  none"

echo "twin estimate against the plant's truth (monitor --validate):"
grep -E 'validation|residual' "$out/monitor.err" | sed 's/^ */  /' || echo "  (no validation data)"
