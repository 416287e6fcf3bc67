#!/usr/bin/env bash
# `make bench`: vsd's z-buffer against Mesa's llvmpipe on the same mesh and view, in one run, at
# 1920x1080; then `vsd bench` on the same mesh; then vsd's ray caster against Embree on armadillo
# and on a 9x9 grid of bunnies (6.1 million triangles). Results go to bench-results/.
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
# Until vsd has a "raycast" algorithm, Embree is measured alone rather than failing the run.
embree_flags=()
if ! grep -q '^raycast ' <<<"$("$build/bin/vsd" algos)"; then
  echo "bench.sh: vsd has no raycast algorithm yet; vsd_bench_embree runs Embree alone" >&2
  embree_flags=(--embree-only)
fi
"$build/bin/vsd_bench_embree" "$meshes/armadillo.off" --width 1920 --height 1080 --frames 10 \
  "${embree_flags[@]}" --json bench-results/raycast_vs_embree_armadillo.json
"$build/bin/vsd_bench_embree" "$meshes/bunny00.off" --grid 9 --width 1920 --height 1080 --frames 10 \
  "${embree_flags[@]}" --json bench-results/raycast_vs_embree_bunny00_grid9.json
