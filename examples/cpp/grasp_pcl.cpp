// The same as grasp_one, for a program that already works with PCL: the cloud
// is loaded by pcl::io::loadPCDFile and handed over with geograsp::from_pcl.
#include <pcl/io/pcd_io.h>

#include <cstdio>
#include <exception>

#include "geograsp/geograsp.hpp"
#include "geograsp/pcl.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: grasp_pcl CLOUD.pcd\n");
    return 2;
  }
  pcl::PointCloud<pcl::PointXYZRGBA> scene;
  if (pcl::io::loadPCDFile(argv[1], scene) != 0) {
    std::fprintf(stderr, "%s: PCL cannot read it\n", argv[1]);
    return 1;
  }
  try {
    const geograsp::Settings settings;
    const geograsp::LoadedCloud in = geograsp::from_pcl(scene, argv[1]);
    const geograsp::SceneResult result =
        geograsp::compute_grasps(in.cloud, geograsp::camera_frame(in, settings.input), settings);
    for (const geograsp::ObjectResult& o : result.objects) {
      std::printf("object %d: %s", o.id, geograsp::to_string(o.status));
      if (!o.grasps.empty()) {
        const geograsp::Grasp& g = o.grasps[0];
        std::printf(", width %.3f m, contacts (%.3f %.3f %.3f) (%.3f %.3f %.3f)", g.width_m, g.contacts[0].x(),
                    g.contacts[0].y(), g.contacts[0].z(), g.contacts[1].x(), g.contacts[1].y(), g.contacts[1].z());
      }
      std::printf("\n");
    }
    // The labels back in PCL's type: object k is label 2 + k.
    const pcl::PointCloud<pcl::PointXYZRGBL> labelled = geograsp::labels_to_pcl(in.cloud, result);
    std::size_t table = 0;
    for (const pcl::PointXYZRGBL& p : labelled.points) table += p.label == 1;
    std::fprintf(stderr, "%zu table points\n", table);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[1], e.what());
    return 1;
  }
  return 0;
}
