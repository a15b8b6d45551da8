#!/bin/bash
# usage: ipstep.sh STEP_BED_BINARY BED STEPS -> instructions per step and the hash
bin=$1; bed=$2; s=$3
t=$(mktemp -d)
valgrind --tool=callgrind --callgrind-out-file=$t/cg0 $bin $bed 0 > $t/o0 2>$t/e0
valgrind --tool=callgrind --callgrind-out-file=$t/cgs $bin $bed $s > $t/os 2>$t/es
i0=$(grep -m1 "^summary:" $t/cg0 | awk '{print $2}')
is=$(grep -m1 "^summary:" $t/cgs | awk '{print $2}')
echo "$(basename $bin) $(basename $bed) ipstep=$(( (is - i0) / s )) $(cat $t/os)"
rm -rf $t
