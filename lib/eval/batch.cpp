#include "eval/batch.hpp"
#include "eval/truth.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "geograsp/errors.hpp"
#include "geograsp/json.hpp"
#include "geograsp/pipeline.hpp"

namespace geograsp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

bool has_suffix(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  return std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

bool is_cloud_file(const fs::path& p) {
  return has_suffix(p.string(), ".pcd") || has_suffix(p.string(), ".ply");
}

std::string resolve(const std::string& manifest, const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  const fs::path dir = fs::path(manifest).parent_path();
  return dir.empty() ? path : (dir / path).string();
}

void add_directory(const std::string& dir, std::vector<BatchInput>& out) {
  std::vector<std::string> files;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec), end;
       !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec) && is_cloud_file(it->path())) files.push_back(it->path().string());
  if (ec) throw InputError(dir, "cannot list the directory: " + ec.message());
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) out.push_back({f, object_name(f), std::nullopt, std::nullopt, {}});
}

ContactPair pair_from_json(const json& j, const std::string& origin) {
  const json& c = j.is_object() && j.contains("contacts") ? j["contacts"] : j;
  std::vector<double> v;
  auto take = [&](const json& x) {
    if (!x.is_number()) throw InputError(origin, "a reference contact coordinate is not a number");
    v.push_back(x.get<double>());
  };
  if (c.is_array() && c.size() == 2 && c[0].is_array() && c[1].is_array() && c[0].size() == 3 && c[1].size() == 3) {
    for (const json& p : c)
      for (const json& x : p) take(x);
  } else if (c.is_array() && c.size() == 6) {
    for (const json& x : c) take(x);
  } else {
    throw InputError(origin, "a reference must be two contacts: [[x,y,z],[x,y,z]], [x1,...,z2] or {\"contacts\": ...}");
  }
  for (double x : v)
    if (!std::isfinite(x)) throw InputError(origin, "a reference contact coordinate is not finite");
  return {Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5])};
}

void add_manifest(const std::string& manifest, std::vector<BatchInput>& out) {
  std::ifstream in(manifest);
  if (!in) throw InputError(manifest, "cannot open the manifest");
  const bool jsonl = has_suffix(manifest, ".jsonl");
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string where = manifest + ":" + std::to_string(n);
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    line = line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
    if (!jsonl) {
      const std::string path = resolve(manifest, line);
      out.push_back({path, object_name(path), std::nullopt, std::nullopt, {}});
      continue;
    }
    const json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("path") || !j["path"].is_string())
      throw InputError(where, "expected a JSON object with a \"path\" string");
    if (j["path"].get<std::string>().empty()) throw InputError(where, "the \"path\" is empty");  // found by fuzzing
    BatchInput input;
    input.path = resolve(manifest, j["path"].get<std::string>());
    input.name = j.contains("name") && j["name"].is_string() ? j["name"].get<std::string>() : object_name(input.path);
    if (j.contains("reference") && !j["reference"].is_null()) input.reference = pair_from_json(j["reference"], where);
    out.push_back(std::move(input));
  }
}

bool is_number_like(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isdigit(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == 'T' || c == ':';
  }) && std::any_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

double quantile(std::vector<double> v, double q) {  // linear between order statistics
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const std::size_t lo = std::size_t(std::floor(pos)), hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - double(lo)) * (v[hi] - v[lo]);
}

std::string topics_of(const BagContents& bag) {
  std::string list;
  for (const auto& [topic, type] : bag.topics)
    if (type == "sensor_msgs/PointCloud2") list += (list.empty() ? "" : ", ") + topic;
  return list.empty() ? "none" : list;
}

void add_bag(const std::string& path, const BagSelection& bags, std::vector<BatchInput>& out) {
  if (bags.topic.empty()) {
    const BagContents all = scan_bag(path, "");
    throw InputError(path, "a bag needs --topic; its PointCloud2 topics: " + topics_of(all));
  }
  BagContents bag = scan_bag(path, bags.topic, bags.every);
  const auto type = bag.topics.find(bags.topic);
  if (type == bag.topics.end() && bag.error.empty())
    throw InputError(path, "no topic " + bags.topic + "; its PointCloud2 topics: " + topics_of(bag));
  if (type != bag.topics.end() && type->second != "sensor_msgs/PointCloud2")
    throw InputError(path, "topic " + bags.topic + " carries " + type->second + ", not sensor_msgs/PointCloud2");
  const std::string name = object_name(path);
  for (BagMessage& m : bag.messages) {
    BatchInput in{path, name, std::nullopt, std::move(m), {}};
    out.push_back(std::move(in));
  }
  if (!bag.error.empty()) {
    BatchInput in{path, name, std::nullopt, std::nullopt, bag.error};
    out.push_back(std::move(in));
  }
}

}  // namespace

namespace {
std::string bag_message_key(const std::string& path, const std::string& topic, std::uint64_t index) {
  return path + "\n" + topic + "\n" + std::to_string(index);
}
}  // namespace

std::string BatchInput::key() const { return bag ? bag_message_key(path, bag->topic, bag->index) : path; }

std::string record_key(const json& record) {
  const json& in = record.value("input", json::object());
  const std::string path = in.value("path", std::string());
  if (!in.contains("topic") || !in["topic"].is_string() || !in.contains("message_index") ||
      !in["message_index"].is_number_integer() || in["message_index"].get<std::int64_t>() < 0)
    return path;
  return bag_message_key(path, in["topic"].get<std::string>(), in["message_index"].get<std::uint64_t>());
}

std::vector<BatchInput> expand_inputs(const std::vector<std::string>& args, const BagSelection& bags) {
  std::vector<BatchInput> out;
  for (const std::string& a : args) {
    std::error_code ec;
    const fs::file_status st = fs::status(a, ec);
    if (ec || !fs::exists(st)) throw InputError(a, "no such file or directory");
    if (fs::is_directory(st))
      add_directory(a, out);
    else if (has_suffix(a, ".txt") || has_suffix(a, ".jsonl"))
      add_manifest(a, out);
    else if (is_bag_file(a))
      add_bag(a, bags, out);
    else
      out.push_back({a, object_name(a), std::nullopt, std::nullopt, {}});
  }
  return out;
}

std::string object_name(const std::string& path) {
  fs::path dir = fs::path(path).parent_path();
  std::string name = dir.filename().string();
  if (is_number_like(name) && !dir.parent_path().filename().empty()) name = dir.parent_path().filename().string();
  if (name.empty() || name == "." || name == "..") name = fs::path(path).stem().string();
  return name;
}

ContactPair parse_reference(const std::string& text, const std::string& origin) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) throw InputError(origin, "the reference file is empty");
  if (text[first] == '[' || text[first] == '{') {
    const json j = json::parse(text, nullptr, false);
    if (j.is_discarded()) throw InputError(origin, "the reference is not valid JSON");
    return pair_from_json(j, origin);
  }
  std::string line = text.substr(first, text.find('\n', first) - first);
  std::replace(line.begin(), line.end(), ',', ' ');
  std::istringstream in(line);
  std::vector<double> v;
  std::string word;
  while (in >> word) {
    char* end = nullptr;
    const double x = std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0') throw InputError(origin, "the reference has a non-number '" + word + "'");
    v.push_back(x);
  }
  if (v.size() != 6) throw InputError(origin, "the reference line must hold 6 numbers x1,y1,z1,x2,y2,z2 (got " +
                                                  std::to_string(v.size()) + ")");
  return pair_from_json(json(v), origin);
}

double contact_distance_m(const ContactPair& a, const ContactPair& b) {
  const double same = 0.5 * ((a[0] - b[0]).norm() + (a[1] - b[1]).norm());
  const double swapped = 0.5 * ((a[0] - b[1]).norm() + (a[1] - b[0]).norm());
  return std::min(same, swapped);
}

std::pair<int, int> parse_shard(const std::string& text) {
  int k = 0, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &k, &slash, &n, &extra) != 3 || slash != '/' || n < 1 || k < 1 || k > n)
    throw ConfigError("--shard " + text + ": expected K/N with 1 <= K <= N, e.g. 3/8");
  return {k, n};
}

std::string config_id(const json& config) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : json_text(config)) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

json compare_reference(const SceneResult& r, const ContactPair& ref) {
  const ObjectResult* largest = nullptr;
  for (const ObjectResult& o : r.objects)
    if (!largest || o.indices.size() > largest->indices.size()) largest = &o;
  const ContactPair cam = {r.frame.T_camera_cloud * ref[0], r.frame.T_camera_cloud * ref[1]};
  json contacts = json::array();
  for (const auto& p : cam) contacts.push_back(json_point(p));
  if (!largest) return {{"contacts", contacts}, {"error", "no object in the cloud"}};
  if (largest->grasps.empty())
    return {{"object", largest->id}, {"contacts", contacts}, {"error", "the largest object has no grasp"}};
  const Grasp& g = largest->grasps.front();
  const ContactPair ours = {g.contacts[0].cast<double>(), g.contacts[1].cast<double>()};
  return {{"object", largest->id}, {"contacts", contacts}, {"distance_m", json_number(contact_distance_m(cam, ours))}};
}

void SummaryBuilder::Stats::add(const json& rec) {
  ++clouds;
  if (rec.contains("error")) {
    ++failures;
    return;
  }
  ++processed;
  points += rec["input"]["points"].get<double>();
  if (rec.contains("timings_ms")) {
    const json& t = rec["timings_ms"];
    const double ms = t["total"].get<double>() + (t["load"].is_number() ? t["load"].get<double>() : 0.0);
    ++timed;
    time_ms += ms;
    time_ms_sq += ms * ms;
  }
  bool grasped = false;
  for (const json& o : rec["objects"]) {
    ++objects;
    grasped = grasped || !o["grasps"].empty();
    if (o["status"] != "ok") continue;
    ++objects_ok;
    if (!o["grasps"].empty()) ++ranked, rank += o["grasps"][0]["rank"].get<double>();
  }
  with_grasp += grasped;
  if (rec.contains("reference")) {
    const json& ref = rec["reference"];
    if (ref.contains("distance_m"))
      reference_mm.push_back(ref["distance_m"].get<double>() * 1e3);
    else
      ++reference_missing;
  }
}

json SummaryBuilder::Stats::to_json() const {
  auto mean = [](double sum, std::size_t n) { return n ? json_number(sum / double(n)) : json(nullptr); };
  json j = {{"clouds", clouds},
            {"failures", failures},
            {"clouds_with_grasp", with_grasp},
            {"mean_points", mean(points, processed)},
            {"mean_time_ms", mean(time_ms, timed)},
            {"rmse_time_ms", nullptr},
            {"objects", objects},
            {"objects_ok_share", objects ? json_number(double(objects_ok) / double(objects)) : json(nullptr)},
            {"mean_best_rank", mean(rank, ranked)}};
  if (timed) {
    const double m = time_ms / double(timed);
    j["rmse_time_ms"] = json_number(std::sqrt(std::max(0.0, time_ms_sq / double(timed) - m * m)));
  }
  if (!reference_mm.empty() || reference_missing) {
    json r = {{"compared", reference_mm.size()}, {"missing", reference_missing}};
    if (!reference_mm.empty()) {
      r["median_mm"] = json_number(quantile(reference_mm, 0.5));
      r["p90_mm"] = json_number(quantile(reference_mm, 0.9));
      r["within_10mm"] = json_number(double(std::count_if(reference_mm.begin(), reference_mm.end(),
                                                     [](double d) { return d <= 10.0; })) /
                                double(reference_mm.size()));
    }
    j["reference"] = r;
  }
  return j;
}

// The paper's Table 1 groups: basic (boxes, cylinders, spheres) and complex; the
// YCB meshes are not in Table 1 and form their own group.
static std::string truth_group(const std::string& category) {
  if (category == "box" || category == "cylinder" || category == "sphere") return "basic";
  if (category == "mesh") return "ycb";
  return category;
}

void SummaryBuilder::add(const json& record) {
  const std::string name = record.value("name", std::string("-"));
  overall_.add(record);
  by_name_[name].add(record);
  if (record.contains("truth") && record["truth"].contains("objects"))
    for (const json& t : record["truth"]["objects"]) {
      const std::string category = t.value("category", std::string("-"));
      for (const std::string& key : {std::string("(all)"), category, "group:" + truth_group(category)}) {
        TruthStats& ts = truth_[key];
        ++ts.objects;
        ts.recalled += t.value("recalled", false);
        ts.succeeded += t.value("success", false);
        ts.held += t.value("success_without_collisions", false);
        ts.given += t.value("grasp_given", false);
        const json c = t.value("collision", json());
        if (c.is_object() && t.value("success_without_collisions", false)) {
          ++ts.collided_part[c.value("part", std::string("?"))];
          ++ts.collided_with[c.value("with", std::string("?"))];
        }
        const json h = t.value("holds_at_mu", json());
        for (std::size_t k = 0; k < kMuGrid.size(); ++k)
          ts.holds_at[k] += h.is_number() && h.get<double>() <= kMuGrid[k] + 1e-9;
      }
    }
}

json SummaryBuilder::summary() const {
  json names = json::object();
  for (const auto& [name, stats] : by_name_) names[name] = stats.to_json();
  json out = {{"overall", overall_.to_json()}, {"by_name", names}};
  if (truth_.empty()) return out;
  auto block = [](const TruthStats& t) {
    json curve = json::array();
    for (std::size_t k = 0; k < kMuGrid.size(); ++k)
      curve.push_back({{"mu", kMuGrid[k]}, {"success_rate", json_number(double(t.holds_at[k]) / double(t.objects))}});
    return json{{"objects", t.objects},
                {"success_rate", json_number(double(t.succeeded) / double(t.objects))},
                {"success_rate_without_collisions", json_number(double(t.held) / double(t.objects))},
                {"grasps_given", t.given},
                {"success_of_given", t.given ? json_number(double(t.succeeded) / double(t.given)) : json(nullptr)},
                {"held_but_collided", {{"part", t.collided_part}, {"with", t.collided_with}}},
                {"segmentation_recall", json_number(double(t.recalled) / double(t.objects))},
                {"success_vs_mu", curve}};
  };
  json by_category = json::object(), by_group = json::object();
  for (const auto& [cat, t] : truth_) {
    if (cat == "(all)") continue;
    if (cat.rfind("group:", 0) == 0)
      by_group[cat.substr(6)] = block(t);
    else
      by_category[cat] = block(t);
  }
  out["truth"] = block(truth_.at("(all)"));
  out["truth"]["by_category"] = by_category;
  out["truth"]["by_group"] = by_group;
  return out;
}

}  // namespace geograsp
