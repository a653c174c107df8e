#!/bin/sh
# The demo's closing summary from its output folder: alerts raised per kind
# (alerts.jsonl); each vehicle's outcome from the plant's truth (plant.jsonl):
# for a vehicle that tipped over, the lead time of TIP_IMMINENT before its CoM
# crossed the tilt axis (where its true static margin turned negative for
# the last time before the tip-over), else its largest tilt; and the twin's
# estimate error against the truth (the monitor's --validate summary).
set -eu
out=$1
num() { sed -n "s/.*\"$1\":\(-\{0,1\}[0-9.eE+-]*\).*/\1/p"; }

echo "alerts raised, by kind:"
for k in TIP_WARNING TIP_IMMINENT DIVERGENCE STALE_PLANT STALE_TWIN; do
  n=$(grep -c "\"kind\":\"$k\",[^}]*\"state\":\"RAISED\"" "$out/alerts.jsonl" 2>/dev/null || true)
  printf '  %-13s %s\n' "$k" "${n:-0}"
done

echo "each vehicle's outcome (the plant's truth) and the warning the twin gave:"
for v in $(grep '"type":"truth"' "$out/plant.jsonl" | num vehicle | sort -un); do
  # t_ns and static margin of every truth sample of v, then its tip-over time if any
  grep "\"type\":\"truth\",\"vehicle\":$v," "$out/plant.jsonl" |
    sed -n 's/.*"t_ns":\([0-9]*\),.*"tilt_angle":\([-0-9.eE+]*\),.*"static_margin":\([-0-9.eE+]*\|null\),.*/\1 \2 \3/p' >"$out/v$v.truth"
  tip=$(grep "\"type\":\"event\",\"vehicle\":$v,[^}]*\"event\":\"tipover\"" "$out/plant.jsonl" | num t_ns | head -n 1)
  doom=$(grep "\"type\":\"event\",\"vehicle\":$v,[^}]*\"event\":\"tip_inevitable\"" "$out/plant.jsonl" | num t_ns | head -n 1)
  if [ -z "$tip" ]; then
    awk -v v="$v" '{ a = $2 < 0 ? -$2 : $2; if (a > peak) peak = a } END {
      printf "  vehicle %s: no tip-over (largest tilt %.1f deg)\n", v, peak * 57.29578 }' "$out/v$v.truth"
    continue
  fi
  # the CoM crossed the axis where the last stretch of negative margin before the tip began
  cross=$(awk -v tip="$tip" '$1 <= tip && $3 != "null" { if ($3 >= 0) c = ""; else if (c == "") c = $1 } END { print c }' "$out/v$v.truth")
  raise=$(grep "\"vehicle_id\":$v,[^}]*\"kind\":\"TIP_IMMINENT\",[^}]*\"state\":\"RAISED\"" "$out/alerts.jsonl" |
          num raise_t_ns | awk -v c="${cross:-$tip}" '$1 <= c' | tail -n 1)
  if [ -n "$raise" ]; then
    awk -v v="$v" -v t="${cross:-$tip}" -v r="$raise" -v d="${doom:-}" 'BEGIN {
      printf "  vehicle %s: tipped over; CoM over the tilt axis at t = %.2f s; TIP_IMMINENT raised at %.2f s: lead time %.2f s\n",
             v, t / 1e9, r / 1e9, (t - r) / 1e9
      if (d != "")
        printf "    the tip-over was inevitable from t = %.2f s (true dynamic energy margin negative): TIP_IMMINENT %+.2f s after\n",
               d / 1e9, (r - d) / 1e9 }'
  else
    awk -v v="$v" -v t="${cross:-$tip}" 'BEGIN {
      printf "  vehicle %s: tipped over; CoM over the tilt axis at t = %.2f s; NO TIP_IMMINENT before it\n", v, t / 1e9 }'
  fi
done

echo "twin estimate against the plant's truth (monitor --validate):"
grep -E 'validation|residual' "$out/monitor.err" | sed 's/^ */  /' || echo "  (no validation data)"
