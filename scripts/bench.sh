#!/usr/bin/env bash
# `make bench`: vsd's z-buffer against Mesa's llvmpipe on the same mesh and view, in one run, at
# 1920x1080; then `vsd bench` on the same mesh. Results go to bench-results/.
set -euo pipefail
build=${1:-build}
meshes="${VSD_MESH_DIR:-$HOME/.cache/vsd/cgal/data/meshes}"
mkdir -p bench-results
for mesh in armadillo.off bunny00.off; do
  "$build/bin/vsd_bench_mesa" "$meshes/$mesh" --width 1920 --height 1080 --frames 30 \
    --json "bench-results/zbuffer_vs_llvmpipe_${mesh%.off}.json"
done
"$build/bin/vsd" bench "$meshes/armadillo.off" --algo zbuffer --frames 30 --width 1920 --height 1080 \
  --json bench-results/vsd_bench_armadillo.json
