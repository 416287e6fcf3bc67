#!/usr/bin/env bash
# Installs the Debian packages vsd needs (only the missing ones) and unpacks CGAL's real meshes from
# the libcgal-demo package into a cache outside the repository (without installing that package and
# its Qt dependencies).
set -euo pipefail

PACKAGES=(cmake ninja-build g++ pkg-config dpkg-dev xz-utils clang-format clang libclang-rt-14-dev
          libglm-dev libstb-dev libpng-dev nlohmann-json3-dev libcli11-dev libtbb-dev libhwy-dev
          libgtest-dev libgmock-dev libbenchmark-dev libembree-dev libosmesa6-dev librsvg2-bin)
MESH_CACHE="${VSD_CACHE:-$HOME/.cache/vsd}/cgal"

sudo_if_needed() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "deps: installing ${missing[*]}"
  sudo_if_needed apt-get update -qq
  sudo_if_needed env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
fi

if [ ! -f "$MESH_CACHE/data/meshes/armadillo.off" ]; then
  echo "deps: unpacking CGAL's meshes (libcgal-demo) into $MESH_CACHE"
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  if [ -f /usr/share/doc/libcgal-dev/data.tar.gz ]; then
    cp /usr/share/doc/libcgal-dev/data.tar.gz "$tmp/"
  else
    (cd "$tmp" && apt-get download libcgal-demo >/dev/null 2>&1) || {
      sudo_if_needed apt-get update -qq
      (cd "$tmp" && apt-get download libcgal-demo >/dev/null)
    }
    dpkg-deb --fsys-tarfile "$tmp"/libcgal-demo_*.deb |
      tar -x -C "$tmp" ./usr/share/doc/libcgal-dev/data.tar.gz
    mv "$tmp/usr/share/doc/libcgal-dev/data.tar.gz" "$tmp/"
  fi
  mkdir -p "$MESH_CACHE"
  tar -xzf "$tmp/data.tar.gz" -C "$MESH_CACHE"
fi
echo "deps: ok (meshes in $MESH_CACHE/data/meshes)"
