#!/bin/bash
# usage: dep_ab.sh OUT ROUNDS BENCH_DEPOSIT... : interleaved bench_deposit runs (feeding, relaxing; d = 5 and 10, N = 1000, one thread)
out=$1; rounds=$2; shift 2
echo "# deposit $(date +%T), load average $(cut -d' ' -f1-3 /proc/loadavg)" >> $out
for r in $(seq $rounds); do
  for bin in "$@"; do
    RODS_BED_CACHE=/var/tmp/rods-beds $bin --benchmark_filter='BM_Deposit/n:1000/d:(5|10)/fixed:0/case:[12]' 2>/dev/null | grep "^BM_Deposit" | \
      sed -E 's/.*(d:[0-9]+\/fixed:0\/case:[0-9]).*particle_steps_per_s=([0-9.]+)M.*/\1 \2/' | \
      while read b v; do echo "$r $(basename $bin) $b $v" >> $out; done
  done
done
echo "# end $(date +%T)" >> $out
