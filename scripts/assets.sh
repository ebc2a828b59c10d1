#!/usr/bin/env bash
# Fetches the Sweet Home 3D homes and furniture catalogs (Debian packages sweethome3d and
# sweethome3d-furniture) as data only: apt-get download + dpkg-deb -x, so no Java runtime is
# installed. Nothing is fetched when the cache already holds them.
set -euo pipefail
cache="${TOPONAV_DATA_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/toponav}"
mkdir -p "$cache"
for pkg in sweethome3d sweethome3d-furniture; do
  stamp="$cache/$pkg.extracted"
  if [[ -f "$stamp" ]]; then continue; fi
  tmp="$(mktemp -d)"
  echo "assets.sh: fetching $pkg into $cache"
  if ! (cd "$tmp" && apt-get download "$pkg" >/dev/null 2>&1); then
    # A fresh machine may have no package lists yet.
    sudo=""; [[ $(id -u) -ne 0 ]] && sudo="sudo"
    $sudo apt-get update -qq
    (cd "$tmp" && apt-get download "$pkg" >/dev/null)
  fi
  dpkg-deb -x "$tmp"/"$pkg"_*.deb "$cache/root"
  rm -rf "$tmp"
  date -u +%FT%TZ > "$stamp"
done
jar="$cache/root/usr/share/sweethome3d/sweethome3d.jar"
[[ -f "$jar" ]] || { echo "assets.sh: expected $jar after extraction" >&2; exit 1; }
echo "assets.sh: Sweet Home 3D data in $cache/root/usr/share/sweethome3d"
