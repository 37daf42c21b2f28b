#include "eval/compare.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "geograsp/json.hpp"

namespace geograsp {
namespace {

using nlohmann::json;

// A field's place: keys and array positions ("[3]"), outermost first.
using Path = std::vector<std::string>;

bool is_index(const std::string& e) { return !e.empty() && e[0] == '['; }
bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::char_traits<char>::length(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

std::string text_of(const Path& p, std::size_t from = 0) {
  std::string t;
  for (std::size_t i = from; i < p.size(); ++i) t += is_index(p[i]) ? p[i] : (t.empty() ? "" : ".") + p[i];
  return t;
}

// Which tolerance a number at `p` gets: the nearest key that names a kind.
const char* kind_of(const Path& p) {
  static const std::set<std::string> metres = {"contacts", "centroid", "center", "fingertips", "initial_points",
                                               "touch_points", "position"};
  static const std::set<std::string> radians = {"normals", "normal", "axis", "axes", "direction", "quaternion_wxyz",
                                                "true_normals"};
  static const std::set<std::string> ranks = {"rank", "r1", "r2", "terms", "score"};
  std::vector<std::string> indices;  // positions below the key being looked at
  for (std::size_t i = p.size(); i-- > 0;) {
    const std::string& e = p[i];
    if (is_index(e)) {
      indices.insert(indices.begin(), e);
      continue;
    }
    // A 4 x 4 transform: the translation column is in metres, the rotation in radians.
    if (e.rfind("T_", 0) == 0 && indices.size() == 2) return indices[1] == "[3]" && indices[0] != "[3]" ? "m" : "rad";
    if (e == "plane" && indices.size() == 1) return indices[0] == "[3]" ? "m" : "rad";  // normal, offset
    if (ends_with(e, "_m") || metres.count(e)) return "m";
    if (ends_with(e, "_rad") || radians.count(e)) return "rad";
    if (ranks.count(e)) return "rank";
    indices.clear();
  }
  return "other";
}

double tolerance_of(const char* kind, const CompareTolerances& t) {
  const std::string k = kind;
  return k == "m" ? t.m : k == "rad" ? t.rad : k == "rank" ? t.rank : t.other;
}

bool ignored(const Path& p, const CompareTolerances& t) {
  Path keys;
  for (const std::string& e : p)
    if (!is_index(e)) keys.push_back(e);
  for (const std::string& rule : t.ignore) {
    if (rule.empty()) continue;
    if (rule.find('.') == std::string::npos) {
      if (std::find(keys.begin(), keys.end(), rule) != keys.end()) return true;
      continue;
    }
    std::string joined;
    for (const std::string& k : keys) {
      joined += (joined.empty() ? "" : ".") + k;
      if (joined == rule) return true;
    }
  }
  return false;
}

struct Comparer {
  const CompareTolerances& tol;
  std::vector<Difference>& out;
  std::string cloud, object;

  void note(const Path& p, std::size_t from, const json& g, const json& n, double delta, double tolerance,
            std::string kind) {
    out.push_back({cloud, object, text_of(p, from), g, n, delta, tolerance, std::move(kind)});
  }

  // Everything below `p`; `from` is where the displayed field name starts.
  void walk(const json& g, const json& n, Path& p, std::size_t from) {
    if (ignored(p, tol)) return;
    if (g.is_object() && n.is_object()) {
      std::set<std::string> keys;
      for (auto it = g.begin(); it != g.end(); ++it) keys.insert(it.key());
      for (auto it = n.begin(); it != n.end(); ++it) keys.insert(it.key());
      for (const std::string& k : keys) {
        p.push_back(k);
        if (!ignored(p, tol)) {
          if (!n.contains(k))
            note(p, from, g[k], json(), 0, 0, "missing");
          else if (!g.contains(k))
            note(p, from, json(), n[k], 0, 0, "extra");
          else
            walk(g[k], n[k], p, from);
        }
        p.pop_back();
      }
      return;
    }
    if (g.is_array() && n.is_array()) {
      if (g.size() != n.size()) {
        note(p, from, json(g.size()), json(n.size()), 0, 0, "length");
        return;
      }
      for (std::size_t i = 0; i < g.size(); ++i) {
        p.push_back("[" + std::to_string(i) + "]");
        walk(g[i], n[i], p, from);
        p.pop_back();
      }
      return;
    }
    if (g.is_number() && n.is_number()) {
      if (g.is_number_integer() && n.is_number_integer()) {
        if (g != n) note(p, from, g, n, std::abs(g.get<double>() - n.get<double>()), 0, "exact");
        return;
      }
      const double a = g.get<double>(), b = n.get<double>(), delta = std::abs(a - b);
      const char* kind = kind_of(p);
      const double t = tolerance_of(kind, tol);
      if (!(delta <= t)) note(p, from, g, n, delta, t, kind);
      return;
    }
    if (g != n) note(p, from, g, n, 0, 0, "exact");
  }
};

Eigen::Vector3d vec(const json& v) {
  if (!v.is_array() || v.size() != 3) return Eigen::Vector3d::Constant(std::nan(""));
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

// Whether point p lies in the object's oriented box, grown by `margin`.
bool in_box(const json& o, const Eigen::Vector3d& p, double margin) {
  const json& box = o.value("obb", json::object());
  if (!box.contains("axes") || !box.contains("center") || !box.contains("size_m")) return false;
  const Eigen::Vector3d c = vec(box["center"]), size = vec(box["size_m"]);
  for (int k = 0; k < 3; ++k)
    if (!(std::abs((p - c).dot(vec(box["axes"][std::size_t(k)]))) <= 0.5 * size[k] + margin)) return false;
  return true;
}

double centroid_distance(const json& a, const json& b) {
  return (vec(a.value("centroid", json())) - vec(b.value("centroid", json()))).norm();
}

bool same_object(const json& a, const json& b, double margin) {
  if (centroid_distance(a, b) <= margin) return true;
  return in_box(a, vec(b.value("centroid", json())), margin) && in_box(b, vec(a.value("centroid", json())), margin);
}

// Golden object k -> new object index (-1: none). By id first where the centroids are within the margin,
// then by box overlap, nearest centroid. (Boxes alone would pair two touching objects whose boxes hold
// each other's centroids when the segmentation renumbered them.)
std::vector<int> match_objects(const json& golden, const json& now, double margin) {
  std::vector<int> match(golden.size(), -1);
  std::vector<bool> taken(now.size(), false);
  for (std::size_t g = 0; g < golden.size(); ++g)
    for (std::size_t n = 0; n < now.size(); ++n)
      if (!taken[n] && golden[g].value("id", -1) == now[n].value("id", -2) &&
          centroid_distance(golden[g], now[n]) <= margin) {
        match[g] = int(n), taken[n] = true;
        break;
      }
  for (std::size_t g = 0; g < golden.size(); ++g) {
    if (match[g] >= 0) continue;
    double best = INFINITY;
    for (std::size_t n = 0; n < now.size(); ++n) {
      if (taken[n] || !same_object(golden[g], now[n], margin)) continue;
      const double d = centroid_distance(golden[g], now[n]);
      if (d < best) best = d, match[g] = int(n);
    }
    if (match[g] >= 0) taken[std::size_t(match[g])] = true;
  }
  return match;
}

void compare_scene(const json& golden, const json& now, const std::string& cloud, const CompareTolerances& tol,
                   std::vector<Difference>& out) {
  Comparer c{tol, out, cloud, ""};
  Path p;
  if (!golden.is_object() || !now.is_object()) {
    c.walk(golden, now, p, 0);
    return;
  }
  // Scene-level fields, objects and pick order aside.
  json g = golden, n = now;
  const json go = g.value("objects", json::array()), no = n.value("objects", json::array());
  const json gp = g.value("pick_order", json::array()), np = n.value("pick_order", json::array());
  g.erase("objects"), n.erase("objects"), g.erase("pick_order"), n.erase("pick_order");
  c.walk(g, n, p, 0);
  if (!go.is_array() || !no.is_array()) return;
  const std::vector<int> match = match_objects(go, no, std::max(tol.m, 0.01));
  std::map<int, int> to_golden_id;  // new id -> golden id
  std::vector<bool> used(no.size(), false);
  for (std::size_t k = 0; k < go.size(); ++k) {
    const int gid = go[k].value("id", int(k));
    c.object = "object " + std::to_string(gid);
    if (match[k] < 0) {
      p = {"objects"};
      if (!ignored(p, tol)) c.note(p, 1, go[k].value("status", json()), json(), 0, 0, "missing");
      continue;
    }
    const json& other = no[std::size_t(match[k])];
    used[std::size_t(match[k])] = true;
    const int nid = other.value("id", match[k]);
    to_golden_id[nid] = gid;
    if (nid != gid) c.object += " (new " + std::to_string(nid) + ")";
    json a = go[k], b = other;
    a.erase("id"), b.erase("id");
    p = {"objects"};
    c.walk(a, b, p, 1);
  }
  c.object.clear();
  for (std::size_t k = 0; k < no.size(); ++k)
    if (!used[k]) {
      c.object = "new object " + std::to_string(no[k].value("id", int(k)));
      p = {"objects"};
      if (!ignored(p, tol)) c.note(p, 1, json(), no[k].value("status", json()), 0, 0, "extra");
    }
  c.object.clear();
  // The pick order, in golden ids.
  json mapped = json::array();
  for (const json& id : np) mapped.push_back(id.is_number_integer() && to_golden_id.count(id.get<int>())
                                                 ? json(to_golden_id[id.get<int>()])
                                                 : json(nullptr));
  p = {"pick_order"};
  if (!ignored(p, tol) && mapped != gp) c.note(p, 0, gp, np, 0, 0, "exact");
}

std::string key_of(const json& r, std::size_t index) {
  if (r.is_object() && r.contains("input") && r["input"].is_object() && r["input"].contains("path"))
    return r["input"]["path"].is_string() ? r["input"]["path"].get<std::string>() : r["input"]["path"].dump();
  return "#" + std::to_string(r.is_object() ? r.value("index", index) : index);
}

}  // namespace

Comparison compare_records(const std::vector<json>& golden, const std::vector<json>& now,
                           const CompareTolerances& tol) {
  // Pairs: by input path; the rest by batch index (records of another dataset
  // root), then by position.
  std::vector<int> pair(golden.size(), -1);
  std::vector<bool> taken(now.size(), false);
  std::map<std::string, std::size_t> by_path;
  for (std::size_t i = 0; i < now.size(); ++i) by_path.emplace(key_of(now[i], i), i);
  for (std::size_t i = 0; i < golden.size(); ++i) {
    const auto it = by_path.find(key_of(golden[i], i));
    if (it != by_path.end() && !taken[it->second]) pair[i] = int(it->second), taken[it->second] = true;
  }
  auto index_of = [](const json& r, std::size_t i) { return r.is_object() ? r.value("index", i) : i; };
  for (std::size_t i = 0; i < golden.size(); ++i)
    for (std::size_t k = 0; k < now.size() && pair[i] < 0; ++k)
      if (!taken[k] && index_of(golden[i], i) == index_of(now[k], k)) pair[i] = int(k), taken[k] = true;
  Comparison result;
  for (std::size_t i = 0; i < golden.size(); ++i) {
    const std::string key = key_of(golden[i], i);
    const std::size_t before = result.differences.size();
    if (pair[i] < 0)
      result.differences.push_back({key, "", "", json("a record"), json(), 0, 0, "missing"});
    else
      compare_scene(golden[i], now[std::size_t(pair[i])], key, tol, result.differences);
    ++result.clouds;
    result.clouds_differing += result.differences.size() > before;
  }
  for (std::size_t k = 0; k < now.size(); ++k) {
    if (taken[k]) continue;
    result.differences.push_back({key_of(now[k], k), "", "", json(), json("a record"), 0, 0, "extra"});
    ++result.clouds, ++result.clouds_differing;
  }
  return result;
}

Comparison compare_documents(const json& golden, const json& now, const CompareTolerances& tol) {
  auto clouds = [](const json& d) {
    return d.is_object() && d.contains("clouds") && d["clouds"].is_array()
               ? d["clouds"].get<std::vector<json>>()
               : std::vector<json>{d};
  };
  return compare_records(clouds(golden), clouds(now), tol);
}

std::string describe(const Difference& d) {
  auto show = [](const json& v) { return json_excerpt(v, 80); };
  std::string where = d.cloud;
  if (!d.object.empty()) where += (where.empty() ? "" : ": ") + d.object;
  if (!d.field.empty()) where += (where.empty() ? "" : ": ") + d.field;
  if (d.kind == "missing") return where + ": only in golden (" + show(d.golden) + ")";
  if (d.kind == "extra") return where + ": only in new (" + show(d.now) + ")";
  if (d.kind == "length") return where + ": " + show(d.golden) + " entries in golden, " + show(d.now) + " in new";
  std::string line = where + ": golden " + show(d.golden) + ", new " + show(d.now);
  if (d.golden.is_number() && d.now.is_number() && d.tolerance > 0) {
    char buf[96];
    std::snprintf(buf, sizeof buf, " (off by %.3g, tolerance %.3g %s)", d.delta, d.tolerance, d.kind.c_str());
    line += buf;
  }
  return line;
}

}  // namespace geograsp
