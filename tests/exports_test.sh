#!/usr/bin/env bash
# libvsd.so exports the public API (include/vsd/, marked VSD_API) and nothing of src/: no internal
# namespace, no internal class or function, none of the libraries it is built on.
set -euo pipefail
lib=$1
symbols=$(nm -DC --defined-only "$lib" | sed 's/^[0-9a-f]* [A-Za-z] //')
public=$(grep -c '^vsd::\|^typeinfo for vsd::\|^vtable for vsd::' <<<"$symbols" || true)
if [ "$public" -lt 40 ]; then
  echo "exports_test: only $public vsd symbols exported from $lib: is the public API marked VSD_API?"
  exit 1
fi
internal=$(grep -E 'vsd::(raycast|bvh|cli|detail)::|vsd::\(anonymous|vsd::(flatten|append_mesh|triangulate|face_table|cull_faces|facing|clip_polygon|newell_normal|triangulate_polygon|setup_triangle|write_file)\(|vsd::(Rasterizer|RayGenerator|HugePageAllocator|ProgressReporter|FlatScene|TriangleScene)|(hwy|tbb|Assimp|nlohmann)::' <<<"$symbols" || true)
if [ -n "$internal" ]; then
  echo "exports_test: $lib exports internal symbols:"
  echo "$internal" | head -20
  exit 1
fi
echo "exports_test: $public public vsd symbols, nothing internal"
