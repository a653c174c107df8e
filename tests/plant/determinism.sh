#!/bin/sh
# Determinism: the same scenario and seed give byte-identical logs; another seed does not.
# usage: determinism.sh PLANT SCENARIO TMPDIR
set -eu
plant=$1 scen=$2 tmp=$3
"$plant" run "$scen" --no-dds --fast --quiet --log "$tmp/det_a.jsonl"
"$plant" run "$scen" --no-dds --fast --quiet --log "$tmp/det_b.jsonl"
"$plant" run "$scen" --no-dds --fast --quiet --seed 2 --log "$tmp/det_c.jsonl"
cmp "$tmp/det_a.jsonl" "$tmp/det_b.jsonl"
if cmp -s "$tmp/det_a.jsonl" "$tmp/det_c.jsonl"; then
  echo "determinism: another seed gave the same log" >&2
  exit 1
fi
echo "determinism: $(wc -l < "$tmp/det_a.jsonl") identical lines ($(md5sum < "$tmp/det_a.jsonl" | cut -c1-12)); seed 2 differs"
