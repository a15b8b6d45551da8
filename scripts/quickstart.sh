#!/usr/bin/env bash
# Sets everything up and runs the main job on the small default scene: a deposition of 300 rods
# (d = 5) into the paper's box, written to out/quick (run.h5, run.xmf, packing.svg).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/setup.sh" "$here/build"
# --overwrite: running it again replaces the previous quick run.
"$here/build/apps/rods" deposit "$here/examples/quick.toml" --out "$here/out/quick" --overwrite "$@"
