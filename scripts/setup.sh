#!/usr/bin/env bash
# One-command setup: Debian packages, Sweet Home 3D data (no Java), configure + build into build/.
# Idempotent: a second run installs and downloads nothing and rebuilds only what changed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

mapfile -t pkgs < <(grep -v '^\s*#' scripts/packages.txt | sed '/^\s*$/d')

if ! command -v apt-get >/dev/null 2>&1 || ! command -v dpkg-query >/dev/null 2>&1; then
  echo "setup.sh: this system has no apt-get/dpkg; toponav targets Debian 12." >&2
  echo "Install these Debian 12 packages (or your system's equivalents) and rerun:" >&2
  printf '  %s\n' "${pkgs[@]}" >&2
  exit 1
fi

missing=()
for p in "${pkgs[@]}"; do
  st="$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)"
  [[ "$st" == "install ok installed" ]] || missing+=("$p")
done

if ((${#missing[@]})); then
  sudo=""
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null 2>&1 || { echo "setup.sh: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
  fi
  echo "setup.sh: installing ${#missing[@]} packages: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup.sh: all ${#pkgs[@]} packages present"
fi

bash scripts/assets.sh

jobs="${TOPONAV_JOBS:-2}"
if [[ ! -f build/CMakeCache.txt ]]; then
  cmake --preset default
fi
cmake --build build -j"$jobs"
