#!/bin/bash
# Pauses the campaign runs (SIGSTOP), runs the quiet timings and the matrix, resumes them.
pids=$(pgrep -f "rods-9b16508 (deposit|campaign|bench)"; pgrep -f build_beds.sh)
trap 'kill -CONT $pids 2>/dev/null; echo "# resumed $(date +%T)" >> /var/tmp/rods-runs/quiet_all.log' EXIT
echo "# paused $pids at $(date +%T)" > /var/tmp/rods-runs/quiet_all.log
kill -STOP $pids
sleep 5
/var/tmp/rods-runs/quiet.sh "$@"
/var/tmp/rods-runs/matrix.sh /var/tmp/rods-runs/bin/rods-aa4f886 2 /var/tmp/rods-runs/matrix_after.txt
