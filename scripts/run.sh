#!/usr/bin/env bash
# Sets up everything, then starts the workbench on sessions/default.json (the default apartment;
# without that file, the default apartment directly). Other arguments go to the workbench as
# they are (then no default session: e.g. --scene Studio or --session FILE).
#   --offscreen [PNG]   no display: write the window's screenshot (default workbench.png) and exit
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/setup.sh
wb=build/app/toponav-workbench
open=()
[[ -f sessions/default.json ]] && open=(--session sessions/default.json)
if [[ "${1:-}" == "--offscreen" ]]; then
  out="${2:-workbench.png}"
  exec "$wb" --offscreen "${open[@]}" --screenshot "$out"
fi
if [[ $# -gt 0 ]]; then
  exec "$wb" "$@"
fi
exec "$wb" "${open[@]}"
