// Reads a cloud, computes grasps with the default settings, prints one line per
// object: its status and, when it has one, its best grasp's contacts and width.
#include <cstdio>
#include <exception>

#include "geograsp/geograsp.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: grasp_one CLOUD.pcd\n");
    return 2;
  }
  try {
    const geograsp::Settings settings;  // the defaults of config/default.json
    const geograsp::LoadedCloud loaded = geograsp::read_cloud(argv[1]);
    const geograsp::SceneResult result =
        geograsp::compute_grasps(loaded.cloud, geograsp::camera_frame(loaded, settings.input), settings);
    for (const geograsp::ObjectResult& o : result.objects) {
      std::printf("object %d: %s", o.id, geograsp::to_string(o.status));
      if (!o.grasps.empty()) {
        const geograsp::Grasp& g = o.grasps[0];
        std::printf(", width %.3f m, contacts (%.3f %.3f %.3f) (%.3f %.3f %.3f)", g.width_m, g.contacts[0].x(),
                    g.contacts[0].y(), g.contacts[0].z(), g.contacts[1].x(), g.contacts[1].y(), g.contacts[1].z());
      }
      std::printf("\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[1], e.what());
    return 1;
  }
  return 0;
}
