#!/bin/bash
# Quiet timings: pauses the campaign runs (SIGSTOP) for their length, then resumes them.
# usage: quiet.sh OUT_TXT OLD_STEP_BED NEW_STEP_BED NEW_BENCH_STEP
out=$1; old=$2; new=$3; bench=$4
pids=""


sleep 3
echo "# quiet timings $(date +%T); paused: $pids; load average $(cut -d' ' -f1-3 /proc/loadavg)" > $out
now() { date +%s.%N; }
for bed in pile_n6000_d5_bo0_mu0.5_v2 pile_n6000_d10_bo10000_mu0.5_v2; do
  for r in 1 2 3 4 5; do for bin in $old $new; do
    t0=$(now); $bin /var/tmp/rods-beds/$bed.bin 0 > /dev/null; t1=$(now)
    h=$($bin /var/tmp/rods-beds/$bed.bin 3000 | head -1); t2=$(now)
    echo "$bed $r $(basename $bin) load $(echo "$t1 - $t0" | bc) total $(echo "$t2 - $t1" | bc) Mps $(echo "6000 * 3000 / (($t2 - $t1) - ($t1 - $t0)) / 1000000" | bc -l | cut -c1-5) $h" >> $out
  done; done
done
RODS_BED_CACHE=/var/tmp/rods-beds $bench --benchmark_filter='BM_GraphStep/n:6000/d:(5/Bo:0|10/Bo:10000)/threads:[12]/bed:0' \
  --benchmark_repetitions=3 --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true 2>&1 | grep -E "median|mean" >> $out
echo "# end $(date +%T)" >> $out
