#include "targets.hpp"

#include <lzf.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string_view>
#include <vector>

#include "eval/batch.hpp"
#include "geograsp/config.hpp"
#include "geograsp/errors.hpp"
#include "geograsp/frames.hpp"
#include "geograsp/json.hpp"
#include "geograsp/pipeline.hpp"
#include "geograsp/pointcloud2.hpp"
#include "geograsp/rosbag.hpp"
#include "synth/objects.hpp"
#include "eval/truth.hpp"
#include "io/io_detail.hpp"
#include "io/lzf.hpp"

namespace fuzz {
namespace {

using geograsp::Vec3;
using nlohmann::json;

void require(bool ok, const std::string& what) {
  if (!ok) throw FuzzFinding(what);
}

bool finite(const Eigen::Vector3f& v) { return v.allFinite(); }
bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }
bool finite(const Eigen::Isometry3d& T) { return T.matrix().allFinite(); }

// A loaded cloud keeps its promises: sizes agree, and the grid fits.
void check_loaded(const geograsp::LoadedCloud& l, std::size_t file_size) {
  const geograsp::Cloud& c = l.cloud;
  require(c.rgba.empty() || c.rgba.size() == c.size(), "rgba size differs from the point count");
  require(c.labels.empty() || c.labels.size() == c.size(), "label size differs from the point count");
  require(!c.organized() || std::size_t(c.width) * c.height == c.size(), "organized grid does not match the points");
  // An ascii point takes at least 2 bytes per value; compressed data at most
  // 104 bytes out per byte in (lzf's ratio): no point without file bytes behind it.
  require(c.size() <= file_size * 128 + 1, "more points than the file can hold");
  require(finite(l.T_cloud_sensor), "non-finite viewpoint");
}

// Every number the method reports about an object with grasps is finite.
void check_result(const geograsp::SceneResult& r) {
  require(r.table_normal.allFinite(), "non-finite table normal");
  for (const geograsp::ObjectResult& o : r.objects) {
    const std::string id = "object " + std::to_string(o.id) + ": ";
    require(o.status == geograsp::ObjectStatus::ok || !o.message.empty(), id + "a status without a message");
    require(o.status != geograsp::ObjectStatus::ok || !o.grasps.empty(), id + "ok without a grasp");
    if (!o.grasps.empty()) {
      require(finite(o.axis.centroid) && finite(o.axis.axis), id + "non-finite axis");
      require(std::isfinite(o.object_width_m) && std::isfinite(o.area_radius_m), id + "non-finite width");
    }
    for (const geograsp::Grasp& g : o.grasps) {
      require(finite(g.contacts[0]) && finite(g.contacts[1]), id + "non-finite contact");
      require(finite(g.normals[0]) && finite(g.normals[1]), id + "non-finite normal");
      require(std::isfinite(g.width_m) && std::isfinite(g.score.rank), id + "non-finite width or rank");
      require(std::isfinite(g.curvatures[0]) && std::isfinite(g.curvatures[1]), id + "non-finite curvature");
      if (g.hand) {
        require(finite(g.hand->T_camera_palm) && finite(g.hand->T_camera_pregrasp) && finite(g.hand->T_camera_lift),
                id + "non-finite palm pose");
        for (const auto& tip : g.hand->fingertips) require(finite(tip.second), id + "non-finite fingertip");
        for (const auto& f : g.hand->joints_rad)
          for (double q : f.second) require(std::isfinite(q), id + "non-finite pre-shape joint");
      }
      if (g.arm)
        for (const geograsp::IkSolution* k : {&g.arm->pregrasp, &g.arm->grasp, &g.arm->lift})
          if (k->reachable) {
            for (double q : k->q) require(std::isfinite(q), id + "non-finite joint angle");
            require(std::isfinite(k->residual_m) && k->residual_m < 1e-3, id + "IK residual too large");
          }
    }
  }
}

// nlohmann writes NaN as null: the document must hold no null where the
// schema promises a number. A crude but strict test: no "null" inside the
// grasps at all (contacts, normals, widths, poses, joints of reachable targets).
void check_document(const json& doc) {
  for (const json& o : doc.at("objects"))
    for (const json& g : o.at("grasps")) {
      json copy = g;
      if (copy.contains("arm"))
        for (auto& [stage, k] : copy["arm"].items())
          if (k.is_object() && !k.value("reachable", false)) k = json::object();
      require(copy.dump().find("null") == std::string::npos, "null (NaN) in a grasp: " + copy.dump());
    }
}

void cloud_parser(std::string_view bytes, bool ply) {
  geograsp::ReadLimits limits;
  limits.max_points = 200'000;  // keeps each run small; the limit itself is tested elsewhere
  try {
    const geograsp::LoadedCloud l =
        ply ? geograsp::detail::parse_ply(bytes, "fuzz", limits) : geograsp::detail::parse_pcd(bytes, "fuzz", limits);
    check_loaded(l, bytes.size());
  } catch (const geograsp::Error& e) {
    require(std::strlen(e.what()) > 0, "an error without a message");
  }
}

// Reads the fuzz input as a small scene. Byte 0 picks the encoding and the
// settings; byte 1 the image width of organized clouds; the rest are points.
geograsp::Cloud decode_cloud(const std::uint8_t* data, std::size_t size, std::uint8_t mode) {
  geograsp::Cloud c;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const bool specials = mode & 0x80;
  const std::size_t kMaxPoints = 4000;
  auto int8 = [&](std::uint8_t b, float step, float centre) {
    const int v = int(std::int8_t(b));
    if (specials && v == -128) return nan;
    if (specials && v == 127) return inf;
    if (specials && v == -127) return -inf;
    return centre + step * float(v);
  };
  switch (mode & 3) {
    case 0:  // raw floats: anything, huge, tiny, subnormal, NaN
      for (std::size_t i = 0; i + 12 <= size && c.points.size() < kMaxPoints; i += 12) {
        float v[3];
        std::memcpy(v, data + i, 12);
        c.points.emplace_back(v[0], v[1], v[2]);
      }
      break;
    case 1:  // 5 mm steps: duplicates, lines and planes
      for (std::size_t i = 0; i + 3 <= size && c.points.size() < kMaxPoints; i += 3)
        c.points.emplace_back(int8(data[i], 0.005f, 0), int8(data[i + 1], 0.005f, 0), int8(data[i + 2], 0.005f, 0.7f));
      break;
    case 2: {  // 0.5 mm steps, with huge and tiny values among the specials
      for (std::size_t i = 0; i + 6 <= size && c.points.size() < kMaxPoints; i += 6) {
        float v[3];
        for (int a = 0; a < 3; ++a) {
          std::int16_t s;
          std::memcpy(&s, data + i + 2 * a, 2);
          v[a] = (a == 2 ? 0.7f : 0.0f) + 0.0005f * float(s);
          if (specials && s == 32767) v[a] = 1e30f;
          if (specials && s == -32767) v[a] = 1e-30f;
          if (specials && s == -32768) v[a] = nan;
        }
        c.points.emplace_back(v[0], v[1], v[2]);
      }
      break;
    }
    default: {  // a table seen from the side, with the fuzz points on it
      for (int i = 0; i < 40; ++i)
        for (int j = 0; j < 40; ++j) c.points.emplace_back(-0.2f + 0.01f * float(i), 0.15f, 0.5f + 0.01f * float(j));
      for (std::size_t i = 0; i + 3 <= size && c.points.size() < kMaxPoints; i += 3)
        c.points.emplace_back(int8(data[i], 0.002f, 0), int8(data[i + 1], 0.001f, 0.02f),
                              int8(data[i + 2], 0.002f, 0.7f));
    }
  }
  c.width = std::uint32_t(c.points.size());
  return c;
}

}  // namespace

void pcd(const std::uint8_t* data, std::size_t size) {
  cloud_parser({reinterpret_cast<const char*>(data), size}, false);
}

void ply(const std::uint8_t* data, std::size_t size) {
  cloud_parser({reinterpret_cast<const char*>(data), size}, true);
}

// A configuration document, then one --set assignment per line after the first
// empty line. Whatever is accepted must survive a round trip through to_json().
void config(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t split = text.find("\n\n");
  geograsp::Settings s;
  try {
    const json doc = json::parse(text.substr(0, split), nullptr, false);
    if (!doc.is_discarded()) geograsp::apply_config(s, doc, "fuzz");
    if (split != std::string::npos) {
      std::size_t pos = split + 2;
      while (pos < text.size()) {
        const std::size_t end = std::min(text.find('\n', pos), text.size());
        geograsp::apply_override(s, text.substr(pos, end - pos));
        pos = end + 1;
      }
    }
    geograsp::validate(s);
  } catch (const geograsp::Error& e) {
    require(std::strlen(e.what()) > 0, "an error without a message");
    return;
  }
  const json once = geograsp::to_json(s);
  geograsp::Settings again;
  try {
    geograsp::apply_config(again, once, "round trip");
    geograsp::validate(again);
  } catch (const geograsp::Error& e) {
    throw FuzzFinding(std::string("accepted settings do not read back: ") + e.what());
  }
  require(geograsp::to_json(again) == once, "settings change in a round trip");
}

void reference(const std::uint8_t* data, std::size_t size) {
  try {
    const geograsp::ContactPair p = geograsp::parse_reference({reinterpret_cast<const char*>(data), size}, "fuzz");
    require(p[0].allFinite() && p[1].allFinite(), "a reference with a non-finite contact");
    require(std::isfinite(geograsp::contact_distance_m(p, p)), "non-finite distance");
  } catch (const geograsp::Error& e) {
    require(std::strlen(e.what()) > 0, "an error without a message");
  }
}

void grasp(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return;
  const std::uint8_t mode = data[0], shape = data[1];
  geograsp::LoadedCloud loaded;
  loaded.cloud = decode_cloud(data + 2, size - 2, mode);
  geograsp::Cloud& c = loaded.cloud;
  const std::uint32_t width = std::uint32_t(shape & 0x3f) + 2;
  if ((mode & 4) && c.size() >= 2 * width) {  // organized: whole rows of the image
    c.points.resize(c.size() / width * width);
    c.width = width;
    c.height = std::uint32_t(c.size() / width);
  }
  geograsp::Settings s;
  s.compute.threads = 1;
  s.output.timings = false;
  static const char* const kHands[] = {"allegro-left", "robotiq-2f-85", "franka-hand", ""};
  const char* hand = kHands[(mode >> 4) & 3];
  if (*hand)
    geograsp::apply_override(s, std::string("hand.profile=") + hand);
  else
    s.hand.enabled = false;
  if (mode & 8) {  // a z-up cloud, camera 1 m up looking 45 deg down
    s.input.frame = "zup";
    const double c = std::sqrt(0.5);
    s.input.T_zup_camera = {1, 0, 0, 0, 0, -c, c, 0, 0, -c, -c, 1, 0, 0, 0, 1};
  }
  if (mode & 0x40) s.table.enabled = false;
  if (shape & 0x40) s.cluster.min_points = 3;  // let tiny objects reach the grasp stages
  if (shape & 0x80) s.grasp.outlier_neighbours = 4;
  try {
    const geograsp::CameraFrame frame = geograsp::camera_frame(loaded, s.input);
    const geograsp::SceneResult r = geograsp::compute_grasps(c, frame, s);
    check_scene(r, geograsp::scene_json(loaded, r, s));
    {  // and the image-grid segmentation: on the cloud's grid, or the one an unorganized cloud is projected onto
      s.cluster.method = "convex";
      const geograsp::SceneResult split = geograsp::compute_grasps(c, frame, s);
      check_scene(split, geograsp::scene_json(loaded, split, s));
    }
  } catch (const geograsp::Error& e) {
    require(std::strlen(e.what()) > 0, "an error without a message");
  }
}

void check_scene(const geograsp::SceneResult& result, const nlohmann::json& document) {
  check_result(result);
  check_document(document);
}

// The first 4 bytes (little endian, capped at 1 MB) are the expected size, the
// rest an LZF stream: our decoder must accept exactly what liblzf decodes to
// that size, with the same bytes. (liblzf reads past an empty input: skipped.)
void lzf(const std::uint8_t* data, std::size_t size) {
  if (size < 5) return;
  std::uint32_t expected = 0;
  std::memcpy(&expected, data, 4);
  expected = expected % (1u << 20) + 1;
  std::vector<unsigned char> ours(expected), theirs(expected);
  const bool ok = geograsp::detail::lzf_decompress(data + 4, size - 4, ours.data(), expected);
  const unsigned got = ::lzf_decompress(data + 4, unsigned(size - 4), theirs.data(), expected);
  require(ok == (got == expected), std::string("the decoders disagree: ours ") + (ok ? "accepts" : "rejects") +
                                       ", liblzf decodes " + std::to_string(got) + " of " + std::to_string(expected));
  require(!ok || ours == theirs, "the decoders give different bytes");
}

// A folder of this process for the files the readers below need (they read paths, not bytes),
// removed with its files when the process ends (each test process of the corpus replay makes one).
const std::string& scratch() {
  struct Folder {
    std::string path = (std::filesystem::temp_directory_path() / "geograsp-fuzz-XXXXXX").string();
    Folder() {
      if (!::mkdtemp(path.data())) throw std::runtime_error("fuzz: cannot make a scratch folder");
    }
    ~Folder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder folder;
  return folder.path;
}

void put(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
}

// Every number of a JSON value is finite (the writer turns NaN into null: none may appear).
void require_finite(const json& j, const std::string& what) {
  if (j.is_number_float()) require(std::isfinite(j.get<double>()), what + ": a non-finite number");
  if (j.is_structured())
    for (const json& e : j) require_finite(e, what);
}

// A truth file (geograsp-truth/1) scored against a fixed scene: the bundled
// set's Coke can standing on the table, rendered and grasped once. Parts of any
// kind, size and pose the bytes say; meshes name files that do not exist.
void truth(const std::uint8_t* data, std::size_t size) {
  using namespace geograsp::synth;
  struct Scene {
    geograsp::Settings settings;
    geograsp::Cloud cloud;
    geograsp::SceneResult result;
  };
  static const Scene scene = [] {
    Scene sc;
    sc.settings.compute.threads = 1;
    const std::vector<ObjectModel> cat = catalogue("");
    const ObjectModel* coke = &cat.front();
    for (const ObjectModel& m : cat)
      if (m.name == "coke") coke = &m;
    const Camera cam = side_camera({0, 0, 0.04}, 1.1, 0.7);
    sc.cloud = render_scene(cam, {{coke, rest(*coke, Eigen::Matrix3d::Identity()), "standing"}}, Table{}, Sensor{});
    sc.result = geograsp::compute_grasps(sc.cloud, geograsp::CameraFrame{}, sc.settings);
    return sc;
  }();
  const std::string path = scratch() + "/scene.truth.json";
  put(path, data, size);
  try {
    const json t = geograsp::score_against_truth(path, scene.cloud, scene.result, scene.settings);
    require_finite(t, "truth block");
    for (const char* key : {"recall", "success_rate"})
      if (t.contains(key) && t[key].is_number())
        require(t[key].get<double>() >= 0 && t[key].get<double>() <= 1, std::string(key) + " outside [0, 1]");
    require(!geograsp::json_text(t).empty(), "the truth block does not print");
  } catch (const geograsp::Error& e) {
    require(std::strlen(e.what()) > 0, "an error without a message");
  }
}

// A batch manifest: .txt when the first byte is even, .jsonl otherwise, the
// rest its text. What it lists need not exist (batch reports those per cloud);
// every input it gives has a path, a name the JSON writer takes, and finite
// reference contacts.
void manifest(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return;
  const std::string path = scratch() + (data[0] % 2 ? "/list.jsonl" : "/list.txt");
  put(path, data + 1, size - 1);
  try {
    for (const geograsp::BatchInput& in : geograsp::expand_inputs({path})) {
      require(!in.path.empty(), "an input without a path");
      require(!geograsp::json_text(json{{"path", in.path}, {"name", in.name}}).empty(), "a name that does not print");
      if (in.reference) require((*in.reference)[0].allFinite() && (*in.reference)[1].allFinite(), "a non-finite reference");
    }
  } catch (const geograsp::Error& e) {
    require(std::strlen(e.what()) > 0, "an error without a message");
  }
}

// The node's and the bag reader's PointCloud2 conversion: the bytes as a ROS 1
// serialized message; a message that decodes is read with a small point limit.
void pointcloud2(const std::uint8_t* data, std::size_t size) {
  try {
    const geograsp::PointCloud2Message m = geograsp::decode_pointcloud2(data, size, "fuzz");
    require(m.data >= data && m.data + m.data_size <= data + size, "data outside the message's bytes");
    const geograsp::PointCloud2Points p = geograsp::read_points(m, "fuzz", {200'000});
    require(p.view.size() == std::size_t(m.width) * m.height, "a point count other than width x height");
    require(p.view.size() * 12 <= m.data_size || m.point_step < 12, "more points than the data holds");
    double sum = 0;
    for (std::size_t i = 0; i < p.view.size(); ++i) sum += double(p.view[i].x());  // every point is readable
    (void)sum;
  } catch (const geograsp::InputError& e) {
    require(std::strlen(e.what()) > 0, "an error without a message");
  }
}

// A bag in memory: scanned without its index, every listed message decoded.
void rosbag(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  geograsp::BagContents bag;
  try {
    bag = geograsp::detail::scan_bag_bytes(bytes, "/cloud", 1);
  } catch (const std::invalid_argument&) {
    return;  // no bag
  }
  for (const geograsp::BagMessage& m : bag.messages) {
    std::string message;
    require(geograsp::detail::bag_message_bytes(bytes, m, message), "a listed message that cannot be read");
    require(message.size() == m.size, "a message of another size than listed");
    pointcloud2(reinterpret_cast<const std::uint8_t*>(message.data()), message.size());
  }
}

Target target(const std::string& name) {
  if (name == "pointcloud2") return &pointcloud2;
  if (name == "rosbag") return &rosbag;
  if (name == "truth") return &truth;
  if (name == "manifest") return &manifest;
  if (name == "pcd") return &pcd;
  if (name == "ply") return &ply;
  if (name == "config") return &config;
  if (name == "reference") return &reference;
  if (name == "grasp") return &grasp;
  if (name == "lzf") return &lzf;
  return nullptr;
}

}  // namespace fuzz
