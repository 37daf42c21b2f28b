// <geograsp/pcl.hpp>: a pcl::PointCloud in memory gives the same grasps as the
// file read by geograsp's own reader, for each point type, and the labels come
// back as PointXYZRGBL.
#include <pcl/io/pcd_io.h>

#include <catch2/catch.hpp>

#include "geograsp/pcl.hpp"
#include "helpers.hpp"

namespace {

template <class PointT>
void same_grasps_as_the_file(const std::string& path) {
  pcl::PointCloud<PointT> theirs;
  REQUIRE(pcl::io::loadPCDFile(path, theirs) == 0);
  const geograsp::LoadedCloud file = geograsp::read_cloud(path);
  const geograsp::LoadedCloud mine = geograsp::from_pcl(theirs, path);
  REQUIRE(mine.cloud.size() == file.cloud.size());
  CHECK(mine.cloud.width == file.cloud.width);
  CHECK(mine.cloud.height == file.cloud.height);
  std::size_t nan = 0;
  for (std::size_t i = 0; i < file.cloud.size(); ++i) {
    const bool finite = geograsp::is_finite(file.cloud.points[i]);
    nan += !finite;
    REQUIRE(geograsp::is_finite(mine.cloud.points[i]) == finite);
    if (finite) REQUIRE(mine.cloud.points[i] == file.cloud.points[i]);
  }
  if (file.cloud.organized()) CHECK(nan > 0);  // the grid's invalid pixels stay
  const bool coloured = std::is_same_v<PointT, pcl::PointXYZRGB> || std::is_same_v<PointT, pcl::PointXYZRGBA>;
  CHECK(mine.cloud.rgba.empty() == !coloured);

  const geograsp::Settings s;
  const geograsp::SceneResult a = geograsp::compute_grasps(file.cloud, geograsp::camera_frame(file, s.input), s);
  const geograsp::SceneResult b = geograsp::compute_grasps(mine.cloud, geograsp::camera_frame(mine, s.input), s);
  REQUIRE(a.objects.size() == b.objects.size());
  REQUIRE_FALSE(a.objects.empty());
  for (std::size_t k = 0; k < a.objects.size(); ++k) {
    REQUIRE(a.objects[k].grasps.size() == b.objects[k].grasps.size());
    for (std::size_t j = 0; j < a.objects[k].grasps.size(); ++j)
      CHECK(a.objects[k].grasps[j].contacts == b.objects[k].grasps[j].contacts);
  }
  CHECK(a.labels == b.labels);

  const pcl::PointCloud<pcl::PointXYZRGBL> labelled = geograsp::labels_to_pcl(mine.cloud, b);
  REQUIRE(labelled.size() == mine.cloud.size());
  CHECK(labelled.width == theirs.width);
  CHECK(labelled.height == theirs.height);
  std::size_t first_object = 0;
  for (std::size_t i = 0; i < labelled.size(); ++i) {
    REQUIRE(labelled.points[i].label == b.labels[i]);
    first_object += labelled.points[i].label == 2;
  }
  CHECK(first_object == b.objects[0].indices.size());
}

}  // namespace

TEST_CASE("pcl adapter: PointXYZ, PointXYZRGB, PointXYZRGBA give the file's grasps", "[pcl]") {
  const std::string organized = test::sample("osd_learn33.pcd");  // 640 x 480 with NaN pixels
  same_grasps_as_the_file<pcl::PointXYZ>(organized);
  same_grasps_as_the_file<pcl::PointXYZRGB>(organized);
  same_grasps_as_the_file<pcl::PointXYZRGBA>(organized);
  same_grasps_as_the_file<pcl::PointXYZ>(test::sample("milk.pcd"));  // unorganized
}

TEST_CASE("pcl adapter: the sensor pose comes with the cloud", "[pcl]") {
  pcl::PointCloud<pcl::PointXYZ> c;
  c.push_back({0.f, 0.f, 1.f});
  c.sensor_origin_ = Eigen::Vector4f(0.1f, 0.2f, 0.3f, 0.f);
  const geograsp::LoadedCloud l = geograsp::from_pcl(c);
  CHECK(l.has_viewpoint);
  CHECK(l.T_cloud_sensor.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.3), 1e-6));
  CHECK_FALSE(geograsp::from_pcl(pcl::PointCloud<pcl::PointXYZ>()).has_viewpoint);
  geograsp::SceneResult wrong;
  CHECK_THROWS_AS(geograsp::labels_to_pcl(l.cloud, wrong), geograsp::Error);
}
