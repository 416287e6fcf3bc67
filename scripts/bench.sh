#!/usr/bin/env bash
# `make bench`: vsd's z-buffer against Mesa's llvmpipe on the same meshes and views, in one run, at
# 1920x1080, and on the small-triangle fill test; then the occlusion queries' throughput; then
# `vsd bench` on the same mesh; then vsd's
# ray caster against Embree on armadillo, on a 9x9 grid of bunnies (6.1 million triangles) and on
# a generated city at street level (3.2 million triangles, bench/city.hpp), and its query batches
# against Embree's ray streams;
# then BSP and depth sort against the
# z-buffer, and their fragment growth over real meshes; then a BSP with a moving object; then the
# peak memory of 8192^2 and 16384^2 renders, whole (zbuffer) and streamed (scanline). Results go to
# bench-results/.
set -euo pipefail
build=${1:-build}
meshes="${VSD_MESH_DIR:-$HOME/.cache/vsd/cgal/data/meshes}"
mkdir -p bench-results
# The z-buffer against llvmpipe: each mesh framed by its bounds (vsd's default camera: the mesh
# small in the picture, many tiny triangles) and seen from closer (--fill: it fills the picture's
# height, where llvmpipe's per-pixel work pays off), then the small-triangle fill test (400,000
# random 10-pixel triangles, back to front and front to back, and depth alone), on one thread and
# on two.
for threads in 1 2; do
  for mesh in armadillo.off bunny00.off; do
    for view in "" --fill; do
      "$build/bin/vsd_bench_mesa" "$meshes/$mesh" --width 1920 --height 1080 --frames 30 \
        --threads "$threads" $view \
        --json "bench-results/zbuffer_vs_llvmpipe_${mesh%.off}${view:+_fill}_t$threads.json"
    done
  done
  for order in "" --front-to-back; do
    "$build/bin/vsd_bench_mesa" --random-triangles 400000 --triangle-area 10 $order \
      --width 1920 --height 1080 --frames 10 --threads "$threads" \
      --json "bench-results/zbuffer_vs_llvmpipe_random${order:+_f2b}_t$threads.json"
  done
  # Depth alone on both sides (vsd's output=depth, llvmpipe's colour writes masked off).
  "$build/bin/vsd_bench_mesa" --random-triangles 400000 --triangle-area 10 --depth-only \
    --width 1920 --height 1080 --frames 10 --threads "$threads" \
    --json "bench-results/zbuffer_vs_llvmpipe_random_depth_only_t$threads.json"
  # The generated city (bench/city.hpp: 8 x 8 blocks, 3.2 million triangles) from street level,
  # with the hierarchical z-buffer against the z-buffer too.
  "$build/bin/vsd_bench_mesa" --city 8 --width 1920 --height 1080 --frames 5 --hzb \
    --threads "$threads" --json "bench-results/zbuffer_vs_llvmpipe_city_t$threads.json"
  # The dense city (CityLayout::dense(20): 7.1 million triangles, depth complexity 23.7 from the
  # street), the hierarchical z-buffer's target: 5x the z-buffer.
  "$build/bin/vsd_bench_mesa" --city 20 --dense --width 1920 --height 1080 --frames 5 --hzb \
    --threads "$threads" --json "bench-results/zbuffer_vs_llvmpipe_dense_city_t$threads.json"
done
# The occlusion-query API: occluder triangles/s and boxes/s of both modes, against MOC's 14-23 M
# 50-pixel triangles/s on one thread (docs/algorithms/occlusion.md); random triangles in both
# orders, then the city from the street.
for threads in 1 2; do
  for order in "" --front-to-back; do
    "$build/bin/vsd_bench_occlusion" --threads "$threads" $order \
      --json "bench-results/occlusion_random${order:+_f2b}_t$threads.json"
  done
  "$build/bin/vsd_bench_occlusion" --city 8 --threads "$threads" --frames 5 \
    --json "bench-results/occlusion_city_t$threads.json"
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
"$build/bin/vsd_bench_embree" --city 8 --width 1920 --height 1080 --frames 10 \
  "${embree_flags[@]}" --json bench-results/raycast_vs_embree_city.json
"$build/bin/vsd_bench_embree" --city 8 --width 1920 --height 1080 --frames 10 --threads 1 \
  "${embree_flags[@]}" --json bench-results/raycast_vs_embree_city_t1.json
# Query batches (vsd::SceneQuery against Embree's ray streams): camera rays in image order and
# shuffled, shadow rays to a point light, random rays, 1024 x 1024 of each.
for name in armadillo city; do
  if [ "$name" = city ]; then scene=(--city 8); else scene=("$meshes/armadillo.off"); fi
  "$build/bin/vsd_bench_embree" "${scene[@]}" --queries --width 1024 --height 1024 --frames 5 \
    --json "bench-results/queries_vs_embree_$name.json"
done
# The list-priority algorithms against the z-buffer on the same view (the BSP's target: a frame
# within 3x of the z-buffer's), then how their fragments grow with the input (the notes warn of
# n^2 at worst: where do real meshes sit?).
"$build/bin/vsd" bench "$meshes/armadillo.off" --algo zbuffer,bsp,depthsort --frames 10 \
  --width 1920 --height 1080 --json bench-results/list_priority_armadillo.json
python3 - bench-results/list_priority_armadillo.json <<'PY'
import json, sys
r = {x["algo"]: x for x in json.load(open(sys.argv[1]))["results"]}
z = r["zbuffer"]["frame_ms_median"]
for a in ("bsp", "depthsort"):
    print(f"{a:10s} frame {r[a]['frame_ms_median']:8.2f} ms = {r[a]['frame_ms_median'] / z:5.2f}x "
          f"the z-buffer's {z:.2f} ms; build {r[a]['build_ms']:.0f} ms")
PY
echo "fragment growth (faces in -> fragments out, build and frame time, 1920x1080):"
for mesh in sphere966.off bunny00.off ChineseDragon-10kv.off fandisk_large.off armadillo.off \
            refined_elephant.off; do
  "$build/bin/vsd" bench "$meshes/$mesh" --algo bsp,depthsort --frames 3 --width 1920 \
    --height 1080 --json "bench-results/fragments_${mesh%.off}.json" >/dev/null
  python3 - "bench-results/fragments_${mesh%.off}.json" "$mesh" <<'PY'
import json, sys
for x in json.load(open(sys.argv[1]))["results"]:
    s = x["stats"]
    print(f"  {sys.argv[2]:24s} {x['algo']:10s} {s['fragments_in']:8.0f} -> "
          f"{s['fragments_out']:8.0f} ({s['fragments_per_input']:.2f}x)  build "
          f"{x['build_ms']:7.1f} ms  frame {x['frame_ms_median']:7.1f} ms")
PY
done
# Moving objects (the Quake split): a bunny marked dynamic turns around a static armadillo. The
# BSP keeps its tree and z-buffers the bunny into the painted frame; update_ms is what moving it
# costs, against rebuilding the tree (build_ms) and against the z-buffer's frame.
cat >bench-results/moving_scene.json <<JSON
{"meshes": {"armadillo": "$meshes/armadillo.off", "bunny": "$meshes/bunny00.off"},
 "objects": [{"mesh": "armadillo"},
             {"mesh": "bunny", "dynamic": true, "transform": {"scale": 60, "translate": [110, 0, 0]}}]}
JSON
"$build/bin/vsd" bench bench-results/moving_scene.json --allow-path "$meshes" --algo zbuffer,bsp \
  --move-dynamic --frames 20 --width 1920 --height 1080 --json bench-results/moving_objects.json \
  >/dev/null
python3 - bench-results/moving_objects.json <<'PY'
import json, sys
r = {x["algo"]: x for x in json.load(open(sys.argv[1]))["results"]}
z, b = r["zbuffer"], r["bsp"]
print(f"moving bunny by a static armadillo: bsp update {b['update_ms_median']:.2f} ms "
      f"(rebuilding the tree: {b['build_ms']:.0f} ms), frame {b['frame_ms_median']:.2f} ms = "
      f"{b['frame_ms_median'] / z['frame_ms_median']:.2f}x the z-buffer's "
      f"{z['frame_ms_median']:.2f} ms; tree built {b['stats']['tree_builds']:.0f} time(s) "
      f"over {b['frames']} moves")
PY
# Memory of a large picture: peak resident memory of a whole `vsd render` of armadillo, the
# z-buffer (the whole frame: it declares 12 bytes a pixel, so 16384 x 16384 needs about 3.2 GB by
# check_frame_size; its peak is measured here, with the row writers) against the
# scanline, which streams rows to the PNG as it finishes them (target: at most a quarter of the
# z-buffer's). Each run is measured in a fresh python3, as ru_maxrss of its one child.
peak_rss() {  # prints the peak resident memory of "$@" in MiB
  python3 - "$@" <<'PY'
import resource, subprocess, sys
subprocess.run(sys.argv[1:], check=True, stdout=subprocess.DEVNULL)
print(f"{resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024:.0f}")
PY
}
for size in 8192 16384; do
  z=$(peak_rss "$build/bin/vsd" render "$meshes/armadillo.off" --algo zbuffer --width "$size" \
    --height "$size" --out "bench-results/memory_zbuffer_$size.png")
  s=$(peak_rss "$build/bin/vsd" render "$meshes/armadillo.off" --algo scanline --width "$size" \
    --height "$size" --out "bench-results/memory_scanline_$size.png")
  echo "memory at ${size}x${size} (armadillo, --out PNG): zbuffer peak ${z} MiB, scanline" \
    "(streamed) ${s} MiB = $(python3 -c "print(f'{$s / $z:.3f}')")x the zbuffer's"
  rm -f bench-results/memory_*_"$size".png
done
# The scan-line against the z-buffer on the same view, frame time at 1920x1080 on real meshes: the
# edges method and the sorted spans, with the ratio to the z-buffer of the same run.
echo "scan-line vs z-buffer, 1920x1080 (frame ms; ratio to the z-buffer):"
for mesh in armadillo.off bunny00.off ChineseDragon-10kv.off fandisk.off elephant.off; do
  "$build/bin/vsd" bench "$meshes/$mesh" --algo zbuffer,scanline --frames 10 --width 1920 \
    --height 1080 --json "bench-results/scanline_${mesh%.off}.json" >/dev/null
  "$build/bin/vsd" bench "$meshes/$mesh" --algo scanline --option method=sorted-spans --frames 10 \
    --width 1920 --height 1080 --json "bench-results/scanline_spans_${mesh%.off}.json" >/dev/null
  python3 - "bench-results/scanline_${mesh%.off}.json" \
    "bench-results/scanline_spans_${mesh%.off}.json" "$mesh" <<'PY'
import json, sys
r = {x["algo"]: x for x in json.load(open(sys.argv[1]))["results"]}
spans = json.load(open(sys.argv[2]))["results"][0]
z, s = r["zbuffer"]["frame_ms_median"], r["scanline"]["frame_ms_median"]
t = spans["frame_ms_median"]
st = r["scanline"]["stats"]
print(f"  {sys.argv[3]:24s} zbuffer {z:7.2f}  scanline {s:7.2f} ({s / z:4.2f}x)  sorted spans "
      f"{t:7.2f} ({t / z:4.2f}x)  spans {st['spans']:.0f}, coherence reuses "
      f"{st['coherence_reuses']:.0f} of {st['coherence_tries']:.0f} tries")
PY
done
# Warnock against the z-buffer: on real meshes (many small polygons, its worst case) and on a few
# large polygons (its best), then how the count of areas grows with polygons and with resolution.
echo "warnock vs z-buffer, 1920x1080 (frame ms; ratio to the z-buffer; areas visited):"
for scene in scenes/two_boxes.json "$meshes/bunny00.off" "$meshes/armadillo.off" \
             "$meshes/ChineseDragon-10kv.off"; do
  name=$(basename "$scene")
  "$build/bin/vsd" bench "$scene" --algo zbuffer,warnock --frames 5 --width 1920 --height 1080 \
    --json "bench-results/warnock_${name%.*}.json" >/dev/null
  python3 - "bench-results/warnock_${name%.*}.json" "$name" <<'PY'
import json, sys
r = {x["algo"]: x for x in json.load(open(sys.argv[1]))["results"]}
z, w = r["zbuffer"]["frame_ms_median"], r["warnock"]["frame_ms_median"]
s = r["warnock"]["stats"]
print(f"  {sys.argv[2]:24s} {r['warnock']['faces']:7d} faces  zbuffer {z:7.2f}  warnock {w:7.2f} "
      f"({w / z:5.2f}x)  areas {s['areas']:9.0f}  pixel-level {s['decided_pixel']:8.0f}")
PY
done
echo "warnock areas against resolution (armadillo):"
for size in 480x270 960x540 1920x1080 3840x2160; do
  "$build/bin/vsd" bench "$meshes/armadillo.off" --algo warnock --frames 1 --warmup 0 \
    --width "${size%x*}" --height "${size#*x}" --json bench-results/warnock_res.json >/dev/null
  python3 - bench-results/warnock_res.json "$size" <<'PY'
import json, sys
x = json.load(open(sys.argv[1]))["results"][0]
s = x["stats"]
print(f"  {sys.argv[2]:10s} areas {s['areas']:9.0f}  levels {s['levels']:3.0f}  frame "
      f"{x['frame_ms_median']:8.1f} ms")
PY
done
# The A-buffer against the z-buffer and against a 4x4 supersampled z-buffer (the z-buffer at 4
# times the width and height, 16 samples a pixel, before any downsampling), at 1920x1080: frame
# time from `vsd bench`, peak memory of a whole `vsd render` to PNG; on a real mesh and on the
# transparent panes (which only the A-buffer composites).
echo "A-buffer vs z-buffer and a 4x4 supersampled z-buffer, 1920x1080 (frame ms, peak MiB):"
for scene in "$meshes/armadillo.off" "$meshes/bunny00.off" scenes/glass_panes.json; do
  name=$(basename "$scene")
  "$build/bin/vsd" bench "$scene" --algo zbuffer,abuffer --frames 10 --width 1920 --height 1080 \
    --json "bench-results/abuffer_${name%.*}.json" >/dev/null
  "$build/bin/vsd" bench "$scene" --algo zbuffer --frames 5 --width 7680 --height 4320 \
    --json "bench-results/abuffer_ss_${name%.*}.json" >/dev/null
  za=$(peak_rss "$build/bin/vsd" render "$scene" --algo abuffer --width 1920 --height 1080 \
    --out bench-results/memory_abuffer.png)
  zz=$(peak_rss "$build/bin/vsd" render "$scene" --algo zbuffer --width 1920 --height 1080 2>/dev/null \
    --out bench-results/memory_zbuffer.png)
  zs=$(peak_rss "$build/bin/vsd" render "$scene" --algo zbuffer --width 7680 --height 4320 2>/dev/null \
    --out bench-results/memory_zbuffer_ss.png)
  python3 - "bench-results/abuffer_${name%.*}.json" "bench-results/abuffer_ss_${name%.*}.json" \
    "$name" "$za" "$zz" "$zs" <<'PY'
import json, sys
r = {x["algo"]: x for x in json.load(open(sys.argv[1]))["results"]}
ss = json.load(open(sys.argv[2]))["results"][0]["frame_ms_median"]
a, z = r["abuffer"]["frame_ms_median"], r["zbuffer"]["frame_ms_median"]
ma, mz, ms = (float(v) for v in sys.argv[4:7])
s = r["abuffer"]["stats"]
print(f"  {sys.argv[3]:22s} abuffer {a:7.1f} ms, {ma:5.0f} MiB | zbuffer {z:6.1f} ms ({a / z:4.1f}x), "
      f"{mz:5.0f} MiB | 4x4 zbuffer {ss:6.1f} ms ({a / ss:4.2f}x), {ms:5.0f} MiB "
      f"({ma / ms:4.2f}x) | fragments/pixel {s['fragments_per_pixel_mean']:.2f}, "
      f"lists {s['pixels_with_lists']:.0f}")
PY
  rm -f bench-results/memory_*.png
done
