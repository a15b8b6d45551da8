#!/bin/bash
# The deposited-bed matrix, before (rods bench of b08110c, where issue 16 started; it reads the
# v2 beds through v1-named links) and after (the given rods binary), interleaved by bed.
# usage: matrix.sh AFTER_BIN ROUNDS OUT_TXT
after=$1; rounds=$2; out=$3
before=/var/tmp/rods-runs/bin/rods-b08110c
for f in /var/tmp/rods-beds/pile_n*_v2.bin; do
  b=$(basename $f | sed 's/^pile_/bed_/; s/_v2.bin$/_v1.bin/'); ln -sf $f /var/tmp/rods-beds-b08/$b
done
echo "# round build N d Bo: rods bench --threads 1,2 --seconds 1 (load average at start: $(cut -d' ' -f1-3 /proc/loadavg))" > $out
for r in $(seq $rounds); do for n in 1500 6000 24000; do for d in 2 5 10; do for bo in 0 10000; do
  for build in before after; do
    if [ $build = before ]; then bin=$before; cache=/var/tmp/rods-beds-b08; else bin=$after; cache=/var/tmp/rods-beds; fi
    $bin bench --n $n --d $d --bo $bo --threads 1,2 --seconds 1 --cache $cache --quiet 2>&1 | grep -E "^ +[12] " | \
      while read line; do echo "$r $build $n $d $bo $line"; done >> $out
  done
done; done; done; done
echo "# done $(date +%T), load average $(cut -d' ' -f1-3 /proc/loadavg)" >> $out
