#!/bin/bash
# builds the benchmark matrix's deposited beds into /var/tmp/rods-beds (one short timing each)
bin=/var/tmp/rods-runs/bin/rods-9b16508
for n in 1500 6000 24000; do for d in 2 5 10; do for bo in 0 10000; do
  echo "== $(date +%T) n=$n d=$d bo=$bo"
  /usr/bin/time -f "%e s wall %U s user" $bin bench --n $n --d $d --bo $bo --threads 1 --seconds 0.2 --cache /var/tmp/rods-beds --quiet 2>&1 | tail -n 3
done; done; done
echo "== done $(date +%T)"
