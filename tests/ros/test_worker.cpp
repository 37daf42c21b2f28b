// The ROS node's core without ROS (apps/geograsp-ros/grasp_worker.cpp): the
// newest cloud wins the slot of one, a bad message becomes an error document,
// a good one the document geograsp-cli writes.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstring>
#include <mutex>
#include <vector>

#include "geograsp/config.hpp"
#include "geograsp/errors.hpp"
#include "geograsp/frames.hpp"
#include "geograsp/io.hpp"
#include "geograsp/json.hpp"
#include "grasp_worker.hpp"
#include "helpers.hpp"

using namespace geograsp_ros;

namespace {

// A cloud file as a PointCloud2 of padded float32 points, owned by the job.
CloudJob job_of(const geograsp::LoadedCloud& l, const std::string& topic) {
  auto bytes = std::make_shared<std::vector<std::uint8_t>>(l.cloud.size() * 16, 0);
  for (std::size_t i = 0; i < l.cloud.size(); ++i) std::memcpy(bytes->data() + 16 * i, l.cloud.points[i].data(), 12);
  CloudJob job;
  job.owner = bytes;
  job.topic = topic;
  geograsp::PointCloud2Message& m = job.message;
  m.width = l.cloud.width, m.height = l.cloud.height;
  m.fields = {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}};
  m.point_step = 16, m.row_step = 16 * m.width;
  m.data = bytes->data(), m.data_size = bytes->size();
  return job;
}

}  // namespace

TEST_CASE("the node's core gives the CLI's document for a message, an error document for a bad one", "[ros]") {
  geograsp::Settings settings;
  geograsp::apply_override(settings, "output.timings=false");
  const auto prepare = [&](const CloudJob&) { return Prepared{settings, Eigen::Isometry3d::Identity(), "camera"}; };
  const geograsp::LoadedCloud milk = geograsp::read_cloud(test::sample("milk.pcd"));
  const CloudOutcome o = process(job_of(milk, "/cloud"), prepare);
  REQUIRE(o.result);
  REQUIRE(o.points);
  CHECK(o.points->in_place());
  nlohmann::json want = geograsp::scene_json(milk, geograsp::compute_grasps(milk.cloud, geograsp::camera_frame(milk, settings.input), settings), settings);
  nlohmann::json got = o.document;
  CHECK(got["input"]["path"] == "/cloud");
  got.erase("input"), want.erase("input");
  CHECK(got == want);

  CloudJob bad = job_of(milk, "/cloud");
  bad.message.data_size -= 16;
  const CloudOutcome e = process(bad, prepare);
  CHECK_FALSE(e.result);
  CHECK(e.document["error"].get<std::string>().find("row_step x height") != std::string::npos);
  CHECK(e.error.rfind("/cloud: PointCloud2: ", 0) == 0);

  // A failed TF lookup (prepare throws) is an error outcome too.
  const CloudOutcome tf = process(job_of(milk, "/cloud"), [](const CloudJob&) -> Prepared {
    throw geograsp::InputError("/cloud", "no transform from camera to base_link");
  });
  CHECK(tf.document["error"] == "no transform from camera to base_link");
  // A problem the method finds (not the message's layout) names the topic too.
  const CloudOutcome refused = process(job_of(milk, "/cloud"), [](const CloudJob&) -> Prepared {
    throw geograsp::ConfigError("input.T_zup_camera is required");
  });
  CHECK(refused.error == "/cloud: input.T_zup_camera is required");
  CHECK(refused.document["error"] == "input.T_zup_camera is required");
}

TEST_CASE("the node's core: a cloud that arrives while one waits replaces it, and is counted", "[ros]") {
  geograsp::Settings settings;
  std::mutex gate;  // held: the worker waits in prepare with its first cloud
  std::unique_lock<std::mutex> hold(gate);
  std::atomic<int> prepared{0};
  std::vector<std::string> done;
  std::mutex done_mutex;
  GraspWorker worker(
      [&](const CloudJob&) {
        ++prepared;
        std::lock_guard<std::mutex> wait(gate);
        return Prepared{settings, Eigen::Isometry3d::Identity(), "camera"};
      },
      [&](const CloudJob& j, const CloudOutcome&) {
        std::lock_guard<std::mutex> lock(done_mutex);
        done.push_back(j.topic);
      });
  const geograsp::LoadedCloud milk = geograsp::read_cloud(test::sample("milk.pcd"));
  CHECK_FALSE(worker.submit(job_of(milk, "first")));
  while (prepared.load() == 0) std::this_thread::yield();  // the first is in hand
  CHECK_FALSE(worker.submit(job_of(milk, "second")));
  CHECK(worker.submit(job_of(milk, "third")));  // replaces the second, waiting
  CHECK(worker.submit(job_of(milk, "fourth")));
  hold.unlock();
  worker.wait_idle();
  CHECK(worker.dropped() == 2);
  CHECK(worker.processed() == 2);
  CHECK(done == std::vector<std::string>{"first", "fourth"});
}
