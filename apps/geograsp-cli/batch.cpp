// geograsp-cli batch: many clouds to one JSON line each, a summary, shards for
// clusters. Each line is written and flushed as its cloud finishes, so a crash
// or Ctrl-C loses nothing finished.
#include <CLI/CLI.hpp>

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "eval/batch.hpp"
#include "geograsp/config.hpp"
#include "geograsp/errors.hpp"
#include "geograsp/io.hpp"
#include "geograsp/json.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "summary.hpp"

namespace cli {
namespace {

using nlohmann::json;

struct BatchOptions {
  std::vector<std::string> inputs;
  SettingsOptions settings;
  std::string output, summary, shard, reference, report;
  geograsp::BagSelection bags;
  int jobs = 1;
  bool resume = false, quiet = false, verbose = false;
};
using Clock = std::chrono::steady_clock;

std::atomic<int> g_signal{0};
std::atomic<bool> g_writing{false};   // a record line is being written
std::atomic<bool> g_stop_now{false};  // a second signal came
constexpr char kStopNow[] =
    "\ninterrupted again: stopping now; the records written so far are whole, --resume completes the rest\n";
constexpr char kFinishing[] = "\ninterrupted: finishing the clouds in flight (interrupt again to stop at once)\n";

void stop_now() {  // async-signal-safe
  [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, kStopNow, sizeof kStopNow - 1);
  _exit(130);
}

extern "C" void on_signal(int sig) {
  if (g_signal.exchange(sig) == 0) {  // the first: finish the clouds in flight
    [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, kFinishing, sizeof kFinishing - 1);
    return;
  }
  // The second: stop at once, unless a line is half written (its writer stops after it).
  g_stop_now.store(true);
  if (!g_writing.load()) stop_now();
}

// SIGINT and SIGTERM, from the start of a batch to its end, only raise a flag:
// the workers finish the clouds in flight, every written line is whole. A
// second signal stops the batch at once, between two lines.
class SignalGuard {
 public:
  SignalGuard() {
    g_signal.store(0);
    g_stop_now.store(false);
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;
  static bool raised() { return g_signal.load() != 0; }

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = long(s + 0.5);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

// A bar on a terminal, a plain line every 10 s otherwise, nothing with -q.
class Progress {
 public:
  Progress(std::size_t total, bool quiet) : total_(total), quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}
  void step(std::size_t done, std::size_t failed) {
    if (quiet_) return;
    const auto now = Clock::now();
    const double since_draw = std::chrono::duration<double>(now - last_).count();
    if (done < total_ && since_draw < (tty_ ? 0.1 : 10.0)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? double(done) / elapsed : 0.0;
    const double eta = rate > 0 ? double(total_ - done) / rate : NAN;
    char tail[160];
    std::snprintf(tail, sizeof tail, "%zu/%zu  %.1f clouds/s  ETA %s%s", done, total_, rate,
                  duration_text(eta).c_str(), failed ? ("  " + std::to_string(failed) + " failed").c_str() : "");
    if (tty_) {
      const int width = 30, fill = total_ ? int(double(width) * double(done) / double(total_)) : width;
      std::fprintf(stderr, "\r[%s%s] %s\033[K", std::string(std::size_t(fill), '#').c_str(),
                   std::string(std::size_t(width - fill), '.').c_str(), tail);
      drawn_ = true;
    } else {
      std::fprintf(stderr, "progress: %s\n", tail);
    }
    std::fflush(stderr);
  }
  // Clears the bar before a log line, and after the last step.
  void clear() {
    if (drawn_) std::fprintf(stderr, "\r\033[K");
    drawn_ = false;
  }

 private:
  std::size_t total_;
  bool quiet_, tty_, drawn_ = false;
  Clock::time_point start_ = Clock::now(), last_ = Clock::time_point{};
};

// Why a cloud's record has no grasp, in one line: no object (and the scene's
// warnings: no table, nothing in the crop box, ...), or every object's status.
std::string why_no_grasp(const json& rec) {
  std::string warnings;
  for (const json& w : rec.value("warnings", json::array()))
    if (w.is_string()) warnings += (warnings.empty() ? "" : "; ") + w.get<std::string>();
  const json& objects = rec.value("objects", json::array());
  if (objects.empty()) return "no object found" + (warnings.empty() ? std::string() : " (" + warnings + ")");
  std::map<std::string, std::size_t> statuses;
  std::string first;
  for (const json& o : objects) {
    ++statuses[o.value("status", std::string("?"))];
    if (first.empty()) first = o.value("message", std::string());
  }
  std::string text = std::to_string(objects.size()) + (objects.size() == 1 ? " object" : " objects") + ", none with a grasp:";
  for (const auto& [status, n] : statuses) text += " " + std::to_string(n) + " " + status;
  if (!first.empty()) text += " (" + first + ")";
  if (!warnings.empty()) text += "; " + warnings;
  return text;
}

int run_batch(const BatchOptions& opt) {
  const SignalGuard signals;
  geograsp::Settings settings;
  std::vector<geograsp::BatchInput> inputs;
  std::pair<int, int> shard{1, 1};
  try {
    settings = load_settings(opt.settings);
    if (!settings.truth.file.empty() && settings.truth.file != "auto")
      throw geograsp::ConfigError("truth.file: batch scores each cloud against the truth file beside it; use "
                                  "--truth auto (not one file, \"" + settings.truth.file + "\")");
    if (!opt.shard.empty()) shard = geograsp::parse_shard(opt.shard);
    inputs = geograsp::expand_inputs(opt.inputs, opt.bags);
  } catch (const geograsp::Error& e) {
    spdlog::error("{}", e.what());
    return kExitInput;
  }
  const json config = geograsp::to_json(settings);
  json results_config = config;
  results_config.erase("compute");  // threads do not change results
  results_config.erase("render");   // nor do pictures
  const std::string id = geograsp::config_id(results_config);
  if (opt.jobs > 1 && settings.compute.threads == 0) settings.compute.threads = 1;  // parallel over clouds instead

  // This shard's share: every N-th input, by position in the expanded list.
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < inputs.size(); ++i)
    if (int(i % std::size_t(shard.second)) == shard.first - 1) mine.push_back(i);

  geograsp::SummaryBuilder summary;
  std::set<std::string> done_paths;
  if (opt.resume) {
    std::vector<json> existing;
    try {
      if (!geograsp::is_regular_file(opt.output) && std::filesystem::exists(opt.output))
        throw geograsp::InputError(opt.output, "--resume needs a regular file to read back and append to");
      existing = read_existing(opt.output);
    } catch (const geograsp::Error& e) {
      spdlog::error("{}", e.what());
      return kExitInput;
    }
    for (const json& r : existing) {
      if (r.contains("config_id") && r["config_id"] != id) {
        spdlog::error("{}: written with another configuration (config_id {}, now {}); use a new output file",
                      opt.output, r["config_id"].get<std::string>(), id);
        return kExitInput;
      }
      if (r.contains("input") && r["input"].contains("path")) done_paths.insert(geograsp::record_key(r));
      summary.add(r);
    }
  }
  std::vector<std::size_t> todo;
  for (std::size_t i : mine)
    if (!done_paths.count(inputs[i].key())) todo.push_back(i);

  if (SignalGuard::raised()) {
    spdlog::error("interrupted before the first cloud; {} is unchanged", opt.output);
    return kExitInterrupted;
  }
  std::FILE* out = nullptr;
  try {
    out = geograsp::open_output_stream(opt.output, opt.resume);
  } catch (const geograsp::Error& e) {
    spdlog::error("{}", e.what());
    return kExitInput;
  }
  if (opt.resume && !done_paths.empty())
    spdlog::info("{}: {} inputs already done, {} to go", opt.output, mine.size() - todo.size(), todo.size());

  // batch --report: thumbnails of this shard's first render.report_thumbnails inputs.
  std::map<std::size_t, std::string> thumbnails;
  std::set<std::size_t> pictured;
  if (!opt.report.empty())
    for (std::size_t i = 0; i < mine.size() && std::int64_t(i) < settings.render.report_thumbnails; ++i)
      pictured.insert(mine[i]);

  Progress progress(todo.size(), opt.quiet);
  std::mutex mutex;  // guards out, summary, progress and the counters
  std::size_t done = 0, failed = 0, no_grasp = 0;
  std::vector<std::pair<std::size_t, std::string>> without_grasp;  // (input index, path: why), for exit 3
  bool write_failed = false;
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (;;) {
      if (SignalGuard::raised()) return;
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      const geograsp::BatchInput& in = inputs[todo[k]];
      std::string reference_error;
      std::optional<geograsp::ContactPair> reference = in.reference;
      if (!reference && !opt.reference.empty()) {
        const std::string ref_path = (std::filesystem::path(in.path).parent_path() / opt.reference).string();
        std::ifstream ref_in(ref_path, std::ios::binary);
        if (!ref_in) {
          reference_error = "no reference file " + ref_path;
        } else {
          const std::string text((std::istreambuf_iterator<char>(ref_in)), {});
          try {
            reference = geograsp::parse_reference(text.substr(0, 1 << 16), ref_path);
          } catch (const geograsp::Error& e) {
            reference_error = e.what();
          }
        }
      }
      const bool want_reference = reference || !reference_error.empty();
      CloudOutputs outputs;
      outputs.thumbnail = pictured.count(todo[k]) > 0;
      const auto extend = [&](const geograsp::SceneResult& r, json& doc) {
        if (reference) doc["reference"] = geograsp::compare_reference(r, *reference);
      };
      CloudRun run;
      json bag_input;  // what a bag message's record says of it, also when it fails
      if (!in.error.empty()) {  // the damage of a bag, after its messages
        run.failed = true;
        run.error = in.path + ": " + in.error;
        run.doc = geograsp::error_json(in.path, in.error);
      } else if (in.bag) {
        const geograsp::BagMessage& m = *in.bag;
        bag_input = {{"topic", m.topic}, {"message_index", m.index}, {"bag_time", {{"sec", m.stamp_sec}, {"nsec", m.stamp_nsec}}}};
        run = run_cloud(in.path, settings, outputs, extend, [&] {
          geograsp::BagCloud c = geograsp::read_bag_cloud(in.path, m, {settings.input.max_points});
          bag_input["frame_id"] = c.frame_id;
          bag_input["stamp"] = {{"sec", c.stamp_sec}, {"nsec", c.stamp_nsec}};
          return std::move(c.loaded);
        });
        // The line on stderr names the message, also for a problem the method found (not the reader).
        const std::string where = in.path + ": message " + std::to_string(m.index) + " on " + m.topic;
        if (run.failed && run.error.rfind(where, 0) != 0 && run.error.rfind(in.path + ": ", 0) == 0)
          run.error = where + run.error.substr(in.path.size());
      } else {
        run = run_cloud(in.path, settings, outputs, extend);
      }
      json& rec = run.doc;
      for (auto it = bag_input.begin(); it != bag_input.end(); ++it) rec["input"][it.key()] = it.value();
      rec.erase("config");  // once, in the summary; config_id ties each record to it
      rec["config_id"] = id;
      rec["index"] = todo[k];
      rec["name"] = in.name;
      if (want_reference && !rec.contains("reference") && !run.failed) rec["reference"] = {{"error", reference_error}};
      const std::string line = geograsp::json_text(rec) + "\n";

      std::lock_guard<std::mutex> lock(mutex);
      g_writing.store(true);
      if (std::fwrite(line.data(), 1, line.size(), out) != line.size() || std::fflush(out) != 0) write_failed = true;
      g_writing.store(false);
      if (g_stop_now.load()) stop_now();
      summary.add(rec);
      if (!run.thumbnail_png.empty()) thumbnails[todo[k]] = std::move(run.thumbnail_png);
      ++done;
      failed += run.failed;
      if (!run.failed && !run.has_grasp) {
        ++no_grasp;
        without_grasp.emplace_back(todo[k], in.path + ": " + why_no_grasp(rec));
      }
      if (run.failed) {
        progress.clear();
        spdlog::error("{}", run.error);
      } else {
        for (const std::string& w : run.warnings) spdlog::debug("{}: {}", in.path, w);
        spdlog::debug("{}: {}", in.path, run.summary);
      }
      progress.step(done, failed);
    }
  };
  const std::size_t jobs = std::max<std::size_t>(1, std::min<std::size_t>(std::size_t(opt.jobs), todo.size()));
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < jobs; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  progress.clear();
  const bool closed = std::fclose(out) == 0;

  if (write_failed || !closed) {
    spdlog::error("{}: write failed: {}", opt.output, std::strerror(errno));
    return kExitInput;
  }
  if (SignalGuard::raised()) {
    spdlog::error("interrupted: {} of {} inputs done and saved in {}; run again with --resume to finish", done,
                  todo.size(), opt.output);
    return kExitInterrupted;
  }
  try {
    const json document = summary_document(summary, "config", config, mine.size());
    finish_summary(document, opt.summary, opt.quiet);
    if (!opt.report.empty()) write_report(opt.report, document, read_existing(opt.output), thumbnails);
  } catch (const geograsp::Error& e) {
    spdlog::error("{}", e.what());
    return kExitInput;
  }
  if (failed) spdlog::error("{} of {} inputs failed", failed, todo.size());
  if (failed) return kExitInput;
  if (no_grasp) {
    // Exit 3 says which clouds and why, in input order (threads finish in any order).
    std::sort(without_grasp.begin(), without_grasp.end());
    if (opt.quiet) {
      spdlog::error("{} of {} clouds have no object with a grasp (exit status 3); without -q the list says which "
                    "and why",
                    no_grasp, todo.size());
    } else {
      spdlog::warn("{} of {} clouds have no object with a grasp (exit status 3):", no_grasp, todo.size());
      const std::size_t shown = std::min<std::size_t>(without_grasp.size(), 20);
      for (std::size_t i = 0; i < shown; ++i) spdlog::warn("  {}", without_grasp[i].second);
      if (shown < without_grasp.size())
        spdlog::warn("  ... and {} more: the records in {} have each one's statuses and warnings",
                     without_grasp.size() - shown, opt.output);
    }
  }
  return no_grasp ? kExitNoGrasp : kExitOk;
}

}  // namespace

void setup_batch(CLI::App& app, int& status) {
  auto opt = std::make_shared<BatchOptions>();
  opt->jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  CLI::App* batch = app.add_subcommand(
      "batch", "Score a dataset: one JSON line per cloud (written as each finishes), a summary, shards");
  batch->add_option("INPUT", opt->inputs, "Clouds, directories (recursive *.pcd, *.ply), manifests (.txt, .jsonl) or ROS 1 bags (with --topic)")
      ->required();
  batch->add_option("-o,--output", opt->output, "Results, one JSON record per input (JSON Lines)")->required();
  batch->add_option("--summary", opt->summary, "Write the summary (per object name and overall) here");
  batch->add_option("--report", opt->report,
                    "Write a self-contained HTML report: summary tables, time against size, rank and reference "
                    "histograms, a thumbnail per cloud (the first render.report_thumbnails)");
  batch->add_option("-j,--jobs", opt->jobs, "Clouds processed in parallel (default: the number of cores)")
      ->check(CLI::Range(1, 1024));
  batch->add_option("--topic", opt->bags.topic,
                    "In ROS 1 bags among the inputs: the sensor_msgs/PointCloud2 topic to score, one record per message");
  batch->add_option("--every", opt->bags.every, "In bags: score every N-th message of the topic, from its first")
      ->check(CLI::Range(std::uint64_t(1), std::uint64_t(1) << 40));
  batch->add_flag("--resume", opt->resume, "Skip inputs already in the results file and append the rest");
  batch->add_option("--shard", opt->shard, "Process the K-th of N deterministic shares of the inputs (K/N, 1-based)");
  batch->add_option("--reference", opt->reference,
                    "File name beside each cloud holding the executed grasp (x1,y1,z1,x2,y2,z2 or JSON)");
  add_settings_options(*batch, opt->settings,
                       "auto: score each cloud against CLOUD.truth.json beside it, when there is one (truth.file)");
  batch->add_flag("-v,--verbose", opt->verbose, "A log line per cloud");
  batch->add_flag("-q,--quiet", opt->quiet, "No progress and no summary table; errors only");
  batch->callback([opt, &status] {
    set_verbosity(opt->verbose, opt->quiet);
    status = run_batch(*opt);
  });
}

}  // namespace cli
