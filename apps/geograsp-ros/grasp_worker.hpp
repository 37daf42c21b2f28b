// The ROS node's core, without ROS: the newest cloud waits in a slot of one, a
// thread of its own computes it as the CLI would, and a callback publishes the
// outcome. The ROS 1 node (node.cpp) is message conversion and publishing around
// it; a ROS 2 node could reuse it as it is.
#pragma once

#include <Eigen/Geometry>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "geograsp/pipeline.hpp"
#include "geograsp/pointcloud2.hpp"
#include "geograsp/settings.hpp"

namespace geograsp_ros {

/// One received cloud: its layout, and whatever keeps its bytes alive (the ROS message).
struct CloudJob {
  std::shared_ptr<const void> owner;
  geograsp::PointCloud2Message message;
  std::string topic;  ///< names the cloud in the document's input.path and in errors
  std::chrono::steady_clock::time_point received;
};

/// What the cloud needs beyond the node's settings, from TF: the settings for
/// this cloud (input.T_zup_camera at its stamp), and the transform of the poses.
struct Prepared {
  geograsp::Settings settings;
  Eigen::Isometry3d T_target_cloud = Eigen::Isometry3d::Identity();  ///< maps the cloud's frame into the target frame
  std::string target_frame;  ///< the poses' frame: the cloud's own when no target frame is asked for
};

/// One cloud through the library. `result` and `points` are set when it worked;
/// `document` is the CLI's geograsp/1 document either way (an error document
/// when not), `error` one line naming the topic and the problem.
struct CloudOutcome {
  std::optional<geograsp::SceneResult> result;
  std::optional<geograsp::PointCloud2Points> points;
  geograsp::CameraFrame frame;
  Prepared prepared;
  nlohmann::json document;
  std::string error;
  double compute_ms = 0;  ///< compute_grasps() alone
};

/// Never throws: a bad message, a failed TF lookup (`prepare` throwing
/// geograsp::Error) or a configuration the cloud cannot use becomes an error outcome.
using Prepare = std::function<Prepared(const CloudJob&)>;
CloudOutcome process(const CloudJob& job, const Prepare& prepare);

/// The slot of one and its thread. `done` runs on the worker thread and must not throw.
class GraspWorker {
 public:
  using Done = std::function<void(const CloudJob&, const CloudOutcome&)>;
  GraspWorker(Prepare prepare, Done done);
  ~GraspWorker();  ///< finishes the cloud in hand, drops the waiting one
  GraspWorker(const GraspWorker&) = delete;
  GraspWorker& operator=(const GraspWorker&) = delete;

  /// Hands a cloud over. A cloud still waiting is replaced (dropped): true then.
  bool submit(CloudJob job);
  std::uint64_t dropped() const;
  std::uint64_t processed() const;
  /// Blocks until no cloud waits and none is being computed.
  void wait_idle();

 private:
  void run();
  Prepare prepare_;
  Done done_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::optional<CloudJob> waiting_;
  bool busy_ = false, stop_ = false;
  std::uint64_t dropped_ = 0, processed_ = 0;
  std::thread thread_;
};

}  // namespace geograsp_ros
