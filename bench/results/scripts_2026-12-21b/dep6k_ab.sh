#!/bin/bash
# usage: [D=5] dep6k_ab.sh OUT ROUNDS BENCH_DEPOSIT... : interleaved bench_deposit runs (feeding, relaxing;
# d = 5 and 10, N = 6000; D: a regex of aspect ratios, default 5|10) on 1 and 2 threads
out=$1; rounds=$2; shift 2
ds=${D:-5|10}
echo "# deposit 6000 $(date +%T), load average $(cut -d' ' -f1-3 /proc/loadavg)" >> $out
for r in $(seq $rounds); do
  for t in 1 2; do
    for bin in "$@"; do
      RODS_BENCH_THREADS=$t RODS_BED_CACHE=/var/tmp/rods-beds $bin --benchmark_filter='BM_Deposit/n:6000/d:('"$ds"')/fixed:0/case:[12]' 2>/dev/null | grep "^BM_Deposit" | \
        sed -E 's/.*(d:[0-9]+\/fixed:0\/case:[0-9]).*particle_steps_per_s=([0-9.]+)M.*/\1 \2/' | \
        while read b v; do echo "$r $(basename $bin) $b/threads:$t $v" >> $out; done
    done
  done
done
echo "# end $(date +%T)" >> $out
