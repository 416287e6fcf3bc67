// render_mesh MESH OUT.png [WIDTH HEIGHT]: renders a mesh with vsd's z-buffer through the public
// API and prints how many faces it saw.
#include <cstdio>
#include <cstdlib>
#include <set>

#include <vsd/vsd.hpp>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: render_mesh MESH OUT.png [WIDTH HEIGHT]\n");
    return 2;
  }
  try {
    const vsd::Scene scene = vsd::load_scene(argv[1]);
    vsd::View view;
    view.width = argc > 4 ? std::atoi(argv[3]) : 640;
    view.height = argc > 4 ? std::atoi(argv[4]) : 480;
    view.camera = vsd::frame_bounds(scene.bounds(), double(view.width) / view.height);

    auto zbuffer = vsd::make_algorithm("zbuffer");
    zbuffer->build(scene);
    vsd::Frame frame = zbuffer->render(view, {});
    vsd::shade(frame, scene, view, vsd::ShadeMode::kLambert);
    vsd::write_png(argv[2], frame);

    std::set<int32_t> seen(frame.face.begin(), frame.face.end());
    seen.erase(-1);
    std::printf("%zu of %zu faces visible, %.0f fragments tested\n", seen.size(),
                scene.face_count(), frame.stats.get("fragments_tested"));
  } catch (const vsd::Error& e) {
    std::fprintf(stderr, "render_mesh: %s\n", e.what());
    return 1;
  }
  return 0;
}
