#!/usr/bin/env bash
# Installs vsd from the build folder into a scratch prefix, builds examples/render_mesh against it
# with find_package(vsd), and renders a mesh with it.
set -euo pipefail
build=$1 source=$2 mesh=$3 flags=${4:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$source/examples/render_mesh" -B "$work/example" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" >/dev/null
cmake --build "$work/example" >/dev/null
out=$("$work/example/render_mesh" "$mesh" "$work/out.png" 320 240)
echo "$out"
[ -s "$work/out.png" ]
grep -Eq '^[1-9][0-9]* of [0-9]+ faces visible' <<<"$out"
