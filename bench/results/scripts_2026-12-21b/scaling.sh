#!/bin/bash
# usage: [THREADS=2] [CORE_LATENCY=core_latency] scaling.sh OUT ROUNDS BENCH_STEP... : interleaved
# bench_step runs (one repetition each) of the 6000-rod d = 5 Bo = 0 and d = 10 Bo = 1e4 beds on 1
# and 2 threads (THREADS: a regex of thread counts, default [12]); one line per benchmark and
# binary. With CORE_LATENCY (bench/core_latency), a "# round R" line with the cores' round trip
# before each round and at the end. scripts_2026-12-21/scaling.sh's, with a filter that also
# matches builds from before the bed:N argument (b08110c).
out=$1; rounds=$2; shift 2
threads=${THREADS:-[12]}
latency() { [ -n "$CORE_LATENCY" ] && echo "# $1 $($CORE_LATENCY 0 1 100000)" >> $out; }
echo "# scaling $(date +%T), load average $(cut -d' ' -f1-3 /proc/loadavg)" >> $out
for r in $(seq $rounds); do
  latency "round $r"
  for bin in "$@"; do
    RODS_BED_CACHE=/var/tmp/rods-beds $bin --benchmark_filter='BM_GraphStep/n:6000/d:(5/Bo:0|10/Bo:10000)/threads:'"$threads"'(/bed:0)?/min' \
      --benchmark_min_time=1 2>/dev/null | grep "^BM_GraphStep" | \
      sed -E 's/.*(d:[0-9]+\/Bo:[0-9]+\/threads:[0-9]).*particle_steps_per_s=([0-9.]+)M.*/\1 \2/' | \
      while read b v; do echo "$r $(basename $bin) $b $v" >> $out; done
  done
done
echo "# end $(date +%T)$([ -n "$CORE_LATENCY" ] && echo " $($CORE_LATENCY 0 1 100000)")" >> $out
