#!/bin/bash
# usage: scaling_lat.sh OUT ROUNDS CORE_LATENCY BENCH_STEP... : as scaling.sh, with the core-to-core round trip before each round
out=$1; rounds=$2; lat=$3; shift 3
echo "# scaling $(date +%T), load average $(cut -d' ' -f1-3 /proc/loadavg)" >> $out
for r in $(seq $rounds); do
  echo "# round $r $($lat 0 1 100000)" >> $out
  for bin in "$@"; do
    RODS_BED_CACHE=/var/tmp/rods-beds $bin --benchmark_filter='BM_GraphStep/n:6000/d:(5/Bo:0|10/Bo:10000)/threads:[12](/bed:0)?/min' \
      --benchmark_min_time=1 2>/dev/null | grep "^BM_GraphStep" | \
      sed -E 's/.*(d:[0-9]+\/Bo:[0-9]+\/threads:[0-9]).*particle_steps_per_s=([0-9.]+)M.*/\1 \2/' | \
      while read b v; do echo "$r $(basename $bin) $b $v" >> $out; done
  done
done
echo "# end $(date +%T) $($lat 0 1 100000)" >> $out
