#!/usr/bin/env bash
# Sets up everything (scripts/setup.sh), checks formatting, then runs every test through ctest.
# Extra arguments go to ctest (e.g. -L unit, -R Pose2).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/setup.sh
bash scripts/format.sh --check
export QT_QPA_PLATFORM=offscreen
ctest --test-dir build --output-on-failure -j"${TOPONAV_JOBS:-2}" "$@"
