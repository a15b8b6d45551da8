#!/bin/bash
# interleaved CPU time (user+sys, seconds) of two or more step_bed binaries: less hurt by other load than wall time
bed=$1; steps=$2; rounds=$3; shift 3
for r in $(seq $rounds); do
  for bin in "$@"; do
    /usr/bin/python3 -c "
import resource, subprocess, sys
subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, check=True)
u = resource.getrusage(resource.RUSAGE_CHILDREN)
print('$r', '$(basename $bin)', '%.3f' % (u.ru_utime + u.ru_stime))" $bin $bed $steps
  done
done
