// geograsp-cli batch and merge: many clouds to one JSON line each, a summary,
// shards for clusters. Each line is written and flushed as its cloud finishes,
// so a crash or Ctrl-C loses nothing finished.
#include "batch.hpp"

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
#include "report.hpp"

namespace cli {
namespace {

using nlohmann::json;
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

// The records already in a results file (complete lines only); the file is cut
// after the last complete line so that appending continues cleanly.
std::vector<json> read_existing(const std::string& path) {
  std::vector<json> records;
  if (!geograsp::is_regular_file(path)) return records;  // stdout, a device or a FIFO: nothing to read back
  std::ifstream in(path, std::ios::binary);
  if (!in) return records;
  std::string line;
  std::streamoff good_end = 0, pos = 0;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const bool complete = !in.eof();  // a last line without '\n' was cut short: dropped
    pos += std::streamoff(line.size()) + (complete ? 1 : 0);
    if (!complete) break;
    json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object())
      throw geograsp::Error(path + ": line " + std::to_string(number) +
                            " is not a geograsp record; not resuming into this file");
    records.push_back(std::move(j));
    good_end = pos;
  }
  in.close();
  std::error_code ec;
  if (std::filesystem::file_size(path, ec) != std::uintmax_t(good_end)) std::filesystem::resize_file(path, std::uintmax_t(good_end), ec);
  if (ec) throw geograsp::Error(path + ": cannot truncate the partial last line: " + ec.message());
  return records;
}

// The summary as the paper's Tables 1 and 3: one row per object name.
std::string summary_table(const json& summary) {
  std::ostringstream o;
  const bool refs = summary["overall"].contains("reference");
  o << std::left << std::setw(24) << "name" << std::right << std::setw(8) << "clouds" << std::setw(8) << "failed"
    << std::setw(10) << "points" << std::setw(10) << "ms" << std::setw(9) << "rmse" << std::setw(8) << "rank"
    << std::setw(8) << "ok";
  if (refs) o << std::setw(8) << "ref" << std::setw(9) << "med_mm" << std::setw(9) << "p90_mm" << std::setw(8) << "<10mm";
  o << "\n";
  auto row = [&](const std::string& name, const json& s) {
    o << std::left << std::setw(24) << (name.size() > 23 ? name.substr(0, 22) + "~" : name) << std::right
      << std::setw(8) << s["clouds"].get<std::size_t>() << std::setw(8) << s["failures"].get<std::size_t>()
      << std::setw(10) << cell(s["mean_points"], 0) << std::setw(10) << cell(s["mean_time_ms"], 2) << std::setw(9)
      << cell(s["rmse_time_ms"], 2) << std::setw(8) << cell(s["mean_best_rank"], 2) << std::setw(8)
      << cell(s["objects_ok_share"], 2);
    if (refs) {
      const json r = s.contains("reference") ? s["reference"] : json::object();
      o << std::setw(8) << (r.contains("compared") ? std::to_string(r["compared"].get<std::size_t>()) : "-")
        << std::setw(9) << cell(r.value("median_mm", json()), 1) << std::setw(9) << cell(r.value("p90_mm", json()), 1)
        << std::setw(8) << cell(r.value("within_10mm", json()), 2);
    }
    o << "\n";
  };
  for (auto it = summary["by_name"].begin(); it != summary["by_name"].end(); ++it) row(it.key(), it.value());
  row("(all)", summary["overall"]);
  return o.str();
}

// `configuration` is "config" (batch: the whole configuration) or "config_id" (merge: its fingerprint).
json summary_document(const geograsp::SummaryBuilder& builder, const char* configuration, const json& config,
                      std::size_t inputs) {
  json s = builder.summary();
  s["schema"] = "geograsp-summary/1";
  s["generator"] = {{"name", "geograsp"}, {"version", geograsp::kVersion}};
  s["inputs"] = inputs;
  s[configuration] = config;
  return s;
}

// The HTML report of `records`, in index order.
void write_report(const std::string& path, const json& summary, std::vector<json> records,
                  const std::map<std::size_t, std::string>& thumbnails) {
  std::stable_sort(records.begin(), records.end(),
                   [](const json& a, const json& b) { return a.value("index", 0) < b.value("index", 0); });
  geograsp::write_output(path, report_html(summary, records, thumbnails));
}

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

void finish_summary(const json& summary, const std::string& path, bool quiet) {
  if (!path.empty()) geograsp::write_output(path, pretty(summary));
  if (!quiet) std::fprintf(stderr, "%s", summary_table(summary).c_str());
}

}  // namespace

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
    inputs = geograsp::expand_inputs(opt.inputs);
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
      if (r.contains("input") && r["input"].contains("path")) done_paths.insert(r["input"]["path"].get<std::string>());
      summary.add(r);
    }
  }
  std::vector<std::size_t> todo;
  for (std::size_t i : mine)
    if (!done_paths.count(inputs[i].path)) todo.push_back(i);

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
      CloudRun run = run_cloud(in.path, settings, outputs, [&](const geograsp::SceneResult& r, json& doc) {
        if (reference) doc["reference"] = geograsp::compare_reference(r, *reference);
      });
      json& rec = run.doc;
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

int run_merge(const MergeOptions& opt) {
  geograsp::SummaryBuilder summary;
  std::set<std::string> seen;
  std::vector<std::pair<std::size_t, std::string>> lines;  // only with -o
  std::vector<json> kept;                                   // only with --report
  json config;
  std::size_t records = 0, duplicates = 0;
  for (const std::string& path : opt.results) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      spdlog::error("{}: cannot open", path);
      return kExitInput;
    }
    std::string line;
    for (std::size_t n = 1; std::getline(in, line); ++n) {
      if (line.empty()) continue;
      const json r = json::parse(line, nullptr, false);
      if (r.is_discarded() || !r.is_object() || !r.contains("input")) {
        if (in.eof()) break;  // a last line cut short by a crash
        spdlog::error("{}:{}: not a batch record", path, n);
        return kExitInput;
      }
      const std::string key = r["input"].value("path", std::string());
      if (!seen.insert(key).second) {
        ++duplicates;
        continue;
      }
      if (r.contains("config_id")) {
        if (config.is_null()) config = r["config_id"];
        if (r["config_id"] != config) {
          spdlog::error("{}:{}: written with another configuration (config_id {}, first {})", path, n,
                        r["config_id"].get<std::string>(), config.get<std::string>());
          return kExitInput;
        }
      }
      summary.add(r);
      ++records;
      if (!opt.output.empty()) lines.emplace_back(r.value("index", std::size_t(0)), line);
      if (!opt.report.empty()) kept.push_back(r);
    }
  }
  if (duplicates) spdlog::warn("{} duplicate records (same input path) skipped", duplicates);
  try {
    if (!opt.output.empty()) {
      std::stable_sort(lines.begin(), lines.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      std::string text;
      for (const auto& l : lines) text += l.second + "\n";
      geograsp::write_output(opt.output, text);
    }
    const json document = summary_document(summary, "config_id", config, records);
    finish_summary(document, opt.summary, opt.quiet);
    if (!opt.report.empty()) write_report(opt.report, document, std::move(kept), {});
  } catch (const geograsp::Error& e) {
    spdlog::error("{}", e.what());
    return kExitInput;
  }
  return kExitOk;
}

}  // namespace cli
