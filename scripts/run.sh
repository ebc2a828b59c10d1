#!/usr/bin/env bash
# Sets up everything, then starts the workbench on the default apartment.
#   --offscreen [PNG]   no display: write the window's screenshot (default workbench.png) and exit
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/setup.sh
wb=build/app/toponav-workbench
if [[ "${1:-}" == "--offscreen" ]]; then
  out="${2:-workbench.png}"
  exec "$wb" --offscreen --screenshot "$out"
fi
exec "$wb" "$@"
