// Batch scoring of recorded datasets: which inputs a batch has, the grasp that
// was executed on each cloud (a reference), and the summary of many records
// (the paper's Tables 1 and 3 for any dataset). The CLI runs the clouds.
#pragma once

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "geograsp/cloud.hpp"
#include "geograsp/rosbag.hpp"

namespace geograsp {

/// Two contacts, in the cloud's own frame.
using ContactPair = std::array<Eigen::Vector3d, 2>;

struct BatchInput {
  std::string path;
  std::string name;                    ///< the object name the summary groups by
  std::optional<ContactPair> reference;  ///< from a .jsonl manifest
  std::optional<BagMessage> bag;       ///< one message of the bag at `path`
  std::string error;                   ///< known to fail before it is read: where a bag is damaged
  /// What --resume matches on: the path, and for a bag message its topic and index.
  std::string key() const;
};

/// Which messages of a bag are clouds to score (batch --topic, --every).
struct BagSelection {
  std::string topic;
  std::uint64_t every = 1;
};

/// Files (any name), directories (recursive, *.pcd and *.ply, sorted), and
/// manifests (.txt: one path per line; .jsonl: {"path", "name", "reference"}
/// per line; relative paths are relative to the manifest). A ROS 1 bag (by its
/// first line, any name) gives one input per message on `bags.topic`, then,
/// when it is damaged, one input carrying the error. Throws InputError for a
/// path that does not exist, a manifest line that cannot be used, or a bag
/// without a topic (or a topic it lacks: the message lists the bag's topics).
std::vector<BatchInput> expand_inputs(const std::vector<std::string>& args, const BagSelection& bags = {});

/// The key() of a batch record ("input": path, and topic and message_index for a bag message).
std::string record_key(const nlohmann::json& record);

/// The object name of a cloud: its folder's name, or the folder above when the
/// folder is a timestamp or a number (dataset/bleach/1561629162/cloud.pcd is "bleach").
std::string object_name(const std::string& path);

/// Parses a reference grasp: "x1,y1,z1,x2,y2,z2" (commas or blanks), or JSON
/// ([[x,y,z],[x,y,z]], [x1..z2] or {"contacts": [[..],[..]]}). Throws InputError.
ContactPair parse_reference(const std::string& text, const std::string& origin);

/// Mean contact distance with the contacts paired whichever way is closer.
double contact_distance_m(const ContactPair& a, const ContactPair& b);

/// "K/N" -> {K, N} with 1 <= K <= N; throws ConfigError.
std::pair<int, int> parse_shard(const std::string& text);

/// The config fingerprint carried by each batch record (FNV-1a of the JSON).
std::string config_id(const nlohmann::json& config);

/// Accumulates batch records (the JSON lines) into the summary. Memory grows
/// with the number of names and of reference comparisons, not with the records.
class SummaryBuilder {
 public:
  void add(const nlohmann::json& record);
  nlohmann::json summary() const;  ///< {"records", "failures", "overall", "by_name", "reference"}

 private:
  struct Stats {
    std::size_t clouds = 0, failures = 0, processed = 0, objects = 0, objects_ok = 0, ranked = 0, timed = 0;
    std::size_t with_grasp = 0;
    double points = 0, time_ms = 0, time_ms_sq = 0, rank = 0;
    std::vector<double> reference_mm;
    std::size_t reference_missing = 0;
    void add(const nlohmann::json& record);
    nlohmann::json to_json() const;
  };
  Stats overall_;
  std::map<std::string, Stats> by_name_;
  struct TruthStats {
    std::size_t objects = 0, recalled = 0, succeeded = 0, held = 0, given = 0;
    std::map<std::string, std::size_t> collided_part, collided_with;  // best grasps that would hold but collide
    std::array<std::size_t, 12> holds_at{};  // objects whose best grasp holds at each mu of kMuGrid
  };
  std::map<std::string, TruthStats> truth_;  // "(all)", by category and by group (basic, complex, ycb)
};

}  // namespace geograsp

namespace geograsp {

struct SceneResult;

/// The executed grasp of a cloud against the best grasp of its largest object:
/// {"object", "contacts" (camera frame), "distance_m"}, or {"error": why} when
/// the largest object has no grasp.
nlohmann::json compare_reference(const SceneResult& result, const ContactPair& reference_in_cloud_frame);

}  // namespace geograsp
