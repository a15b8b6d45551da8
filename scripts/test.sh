#!/usr/bin/env bash
# Sets everything up and runs the test suite.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/setup.sh" "$here/build"
cd "$here/build"
# One job more than the cores: the Slurm test spends most of its minutes waiting on its cluster.
ctest --output-on-failure -j"$(( $(nproc 2>/dev/null || echo 2) + 1 ))"
