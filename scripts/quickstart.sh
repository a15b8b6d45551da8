#!/usr/bin/env bash
# Sets everything up and runs the main job on the small default scene.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/setup.sh" "$here/build"
"$here/build/apps/rods" demo "$@"
