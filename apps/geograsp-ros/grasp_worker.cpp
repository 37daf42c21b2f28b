#include "grasp_worker.hpp"

#include <chrono>
#include <cmath>

#include "geograsp/errors.hpp"
#include "geograsp/frames.hpp"
#include "geograsp/json.hpp"

namespace geograsp_ros {

CloudOutcome process(const CloudJob& job, const Prepare& prepare) {
  using Clock = std::chrono::steady_clock;
  CloudOutcome out;
  try {
    out.prepared = prepare(job);
    const geograsp::Settings& settings = out.prepared.settings;
    const auto t0 = Clock::now();
    out.points = geograsp::read_points(job.message, job.topic, {settings.input.max_points});
    const double load_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    out.frame = geograsp::camera_frame(out.points->view, std::nullopt, settings.input);
    const auto t1 = Clock::now();
    out.result = geograsp::compute_grasps(out.points->view, out.frame, settings);
    out.compute_ms = std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
    const geograsp::InputInfo info{job.topic, "ros/PointCloud2", out.points->fields, job.message.width,
                                   job.message.height};
    out.document = geograsp::scene_json(info, *out.result, settings);
    if (settings.output.timings) out.document["timings_ms"]["load"] = std::round(load_ms * 1e3) / 1e3;
  } catch (const geograsp::Error& e) {
    const auto* input = dynamic_cast<const geograsp::InputError*>(&e);
    out.result.reset();
    out.points.reset();
    out.error = input ? std::string(e.what()) : job.topic + ": " + e.what();  // one line naming the topic
    out.document = geograsp::error_json(job.topic, input && input->path() == job.topic ? input->problem() : e.what());
  } catch (const std::bad_alloc&) {
    out.result.reset();
    out.points.reset();
    out.error = job.topic + ": out of memory";
    out.document = geograsp::error_json(job.topic, "out of memory");
  }
  return out;
}

GraspWorker::GraspWorker(Prepare prepare, Done done)
    : prepare_(std::move(prepare)), done_(std::move(done)), thread_([this] { run(); }) {}

GraspWorker::~GraspWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    waiting_.reset();
  }
  wake_.notify_all();
  thread_.join();
}

bool GraspWorker::submit(CloudJob job) {
  bool replaced;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    replaced = waiting_.has_value();
    dropped_ += replaced;
    waiting_ = std::move(job);
  }
  wake_.notify_one();
  return replaced;
}

std::uint64_t GraspWorker::dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

std::uint64_t GraspWorker::processed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return processed_;
}

void GraspWorker::wait_idle() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return !waiting_ && !busy_; });
}

void GraspWorker::run() {
  for (;;) {
    CloudJob job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || waiting_; });
      if (stop_) return;
      job = std::move(*waiting_);
      waiting_.reset();
      busy_ = true;
    }
    const CloudOutcome outcome = process(job, prepare_);
    done_(job, outcome);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      busy_ = false;
      ++processed_;
    }
    idle_.notify_all();
  }
}

}  // namespace geograsp_ros
