// PLY reader (ascii, binary_little_endian, binary_big_endian): the vertex
// element's x, y, z, and red/green/blue[/alpha] and label when present.
#include <algorithm>
#include <cmath>

#include "io/io_detail.hpp"

namespace geograsp::detail {
namespace {

struct Property {
  std::string name;
  int size = 4;     // bytes of the value (of each list item)
  char kind = 'F';  // 'F', 'I', 'U'
  bool list = false;
  int count_size = 1;  // bytes of a list's length
  char count_kind = 'U';
  std::size_t offset = 0;  // within a fixed-size element
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
  bool fixed() const {
    return std::none_of(props.begin(), props.end(), [](const Property& p) { return p.list; });
  }
  std::size_t size() const {
    std::size_t s = 0;
    for (const Property& p : props) s += std::size_t(p.size);
    return s;
  }
};

[[noreturn]] void fail(const std::string& name, const std::string& problem) {
  throw InputError(name, problem);
}

bool ply_type(std::string_view t, int& size, char& kind) {
  struct T {
    const char* name;
    int size;
    char kind;
  };
  static const T types[] = {{"char", 1, 'I'},  {"int8", 1, 'I'},    {"uchar", 1, 'U'},  {"uint8", 1, 'U'},
                            {"short", 2, 'I'}, {"int16", 2, 'I'},   {"ushort", 2, 'U'}, {"uint16", 2, 'U'},
                            {"int", 4, 'I'},   {"int32", 4, 'I'},   {"uint", 4, 'U'},   {"uint32", 4, 'U'},
                            {"float", 4, 'F'}, {"float32", 4, 'F'}, {"double", 8, 'F'}, {"float64", 8, 'F'}};
  for (const T& x : types)
    if (t == x.name) {
      size = x.size, kind = x.kind;
      return true;
    }
  return false;
}

}  // namespace

LoadedCloud parse_ply(std::string_view bytes, const std::string& name, const ReadLimits& limits) {
  LoadedCloud out;
  out.path = name;
  std::size_t pos = 0;
  std::string_view line;
  next_line(bytes, pos, line);  // "ply", checked by the caller
  std::string format;
  std::vector<Element> elements;
  constexpr std::size_t kMaxHeader = 1 << 20;
  for (;;) {
    if (pos > kMaxHeader || !next_line(bytes, pos, line)) fail(name, "PLY header: no end_header line");
    const auto w = split_words(line);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      if (w.size() < 2 || (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian"))
        fail(name, "PLY header: unknown format " + quote(line));
      format = std::string(w[1]);
    } else if (w[0] == "element") {
      std::uint64_t count = 0;
      if (w.size() != 3 || !parse_uint(w[2], count)) fail(name, "PLY header: bad element line " + quote(line));
      if (elements.size() >= 64) fail(name, "PLY header: more than 64 elements");
      elements.push_back({std::string(w[1]), count, {}});
    } else if (w[0] == "property") {
      if (elements.empty()) fail(name, "PLY header: property before any element");
      Property p;
      if (w.size() == 5 && w[1] == "list") {
        p.list = true;
        if (!ply_type(w[2], p.count_size, p.count_kind) || p.count_kind == 'F' || !ply_type(w[3], p.size, p.kind))
          fail(name, "PLY header: bad list property " + quote(line));
        p.name = std::string(w[4]);
      } else if (w.size() == 3 && ply_type(w[1], p.size, p.kind)) {
        p.name = std::string(w[2]);
      } else {
        fail(name, "PLY header: bad property line " + quote(line));
      }
      if (elements.back().props.size() >= 1024) fail(name, "PLY header: more than 1024 properties");
      p.offset = elements.back().size();
      elements.back().props.push_back(p);
    } else {
      fail(name, "PLY header: unknown line " + quote(line));
    }
  }
  if (format.empty()) fail(name, "PLY header: no format line");
  const auto vertex_it =
      std::find_if(elements.begin(), elements.end(), [](const Element& e) { return e.name == "vertex"; });
  if (vertex_it == elements.end()) fail(name, "PLY header: no vertex element");
  const Element& vertex = *vertex_it;
  const Property *px = nullptr, *py = nullptr, *pz = nullptr, *pr = nullptr, *pg = nullptr, *pb = nullptr,
                 *pa = nullptr, *pl = nullptr;
  for (const Property& p : vertex.props) {
    out.fields.push_back(p.name);
    if (p.list) continue;
    if (p.name == "x") px = &p;
    if (p.name == "y") py = &p;
    if (p.name == "z") pz = &p;
    if (p.name == "red" || p.name == "r") pr = &p;
    if (p.name == "green" || p.name == "g") pg = &p;
    if (p.name == "blue" || p.name == "b") pb = &p;
    if (p.name == "alpha" || p.name == "a") pa = &p;
    if (p.name == "label") pl = &p;
  }
  if (!px || !py || !pz) fail(name, "PLY header: the vertex element has no x, y, z properties");
  if (vertex.count == 0) fail(name, "PLY header: element vertex 0: the cloud is empty");
  if (vertex.count > std::uint64_t(limits.max_points))
    fail(name, "PLY header: " + std::to_string(vertex.count) + " vertices exceed the limit of " +
                   std::to_string(limits.max_points) + " points (input.max_points)");
  const bool colour = pr && pg && pb;
  out.format = "ply/" + format;
  const std::size_t n = std::size_t(vertex.count);
  Cloud& c = out.cloud;
  c.width = std::uint32_t(n);
  c.height = 1;

  auto to_u8 = [](double v, char kind) {
    if (kind == 'F') v *= (v <= 1.0 ? 255.0 : 1.0);  // float colours in [0, 1]
    return std::uint32_t(std::clamp(std::isfinite(v) ? v : 0.0, 0.0, 255.0));
  };

  if (format == "ascii") {
    // Minimal bytes per vertex line: one digit and a separator per property.
    if ((bytes.size() - pos) / (2 * vertex.props.size()) + 1 < n)
      fail(name, "truncated: the header promises " + std::to_string(n) + " vertices but only " +
                     std::to_string(bytes.size() - pos) + " bytes follow");
    c.points.resize(n);
    if (colour) c.rgba.resize(n);
    if (pl) c.labels.resize(n);
    std::size_t line_no = 0;
    for (const Element& e : elements) {
      for (std::uint64_t i = 0; i < e.count; ++i) {
        do {
          if (!next_line(bytes, pos, line))
            fail(name, "truncated: element " + e.name + " ends after " + std::to_string(i) + " of " +
                           std::to_string(e.count) + " lines");
          ++line_no;
        } while (split_words(line).empty());
        if (&e != &vertex) continue;
        const auto w = split_words(line);
        std::vector<double> v(e.props.size());
        std::size_t k = 0;
        for (std::size_t p = 0; p < e.props.size(); ++p) {
          if (k >= w.size()) fail(name, "line " + std::to_string(line_no) + ": too few values");
          if (e.props[p].list) {  // skip the list
            std::uint64_t len = 0;
            if (!parse_uint(w[k], len) || len > w.size()) fail(name, "line " + std::to_string(line_no) + ": bad list");
            k += 1 + std::size_t(len);
            continue;
          }
          if (!parse_double(w[k], v[p]))
            fail(name, "line " + std::to_string(line_no) + ": " + quote(w[k]) + " is not a number");
          ++k;
        }
        auto val = [&](const Property* p) { return v[std::size_t(p - e.props.data())]; };
        c.points[i] = Vec3(float(val(px)), float(val(py)), float(val(pz)));
        if (colour)
          c.rgba[i] = (pa ? to_u8(val(pa), pa->kind) : 255u) << 24 | to_u8(val(pr), pr->kind) << 16 |
                      to_u8(val(pg), pg->kind) << 8 | to_u8(val(pb), pb->kind);
        if (pl) c.labels[i] = std::uint32_t(std::clamp(val(pl), 0.0, 4294967295.0));
      }
      if (&e == &vertex) break;
    }
    return out;
  }

  const bool swap = format == "binary_big_endian";
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t end = bytes.size();
  // Skip the elements before the vertices.
  for (const Element& e : elements) {
    if (&e == &vertex) break;
    if (e.fixed()) {
      if ((end - pos) / std::max<std::size_t>(1, e.size()) < e.count) fail(name, "truncated in element " + e.name);
      pos += std::size_t(e.count) * e.size();
      continue;
    }
    for (std::uint64_t i = 0; i < e.count; ++i)
      for (const Property& p : e.props) {
        if (!p.list) {
          if (end - pos < std::size_t(p.size)) fail(name, "truncated in element " + e.name);
          pos += std::size_t(p.size);
          continue;
        }
        if (end - pos < std::size_t(p.count_size)) fail(name, "truncated in element " + e.name);
        const double len = read_scalar(data + pos, p.count_size, p.count_kind, swap);
        pos += std::size_t(p.count_size);
        if (len < 0 || len * p.size > double(end - pos)) fail(name, "truncated in element " + e.name);
        pos += std::size_t(len) * std::size_t(p.size);
      }
  }
  if (vertex.fixed() && (end - pos) / vertex.size() < n)
    fail(name, "truncated: the header promises " + std::to_string(n) + " vertices (" +
                   std::to_string(n * vertex.size()) + " bytes) but " + std::to_string(end - pos) + " bytes follow");
  c.points.resize(n);
  if (colour) c.rgba.resize(n);
  if (pl) c.labels.resize(n);
  std::vector<std::size_t> offset(vertex.props.size());
  for (std::size_t i = 0; i < n; ++i) {
    // Offsets of this vertex's properties (lists make them vary).
    for (std::size_t p = 0; p < vertex.props.size(); ++p) {
      const Property& pr_ = vertex.props[p];
      offset[p] = pos;
      if (!pr_.list) {
        if (end - pos < std::size_t(pr_.size)) fail(name, "truncated at vertex " + std::to_string(i));
        pos += std::size_t(pr_.size);
        continue;
      }
      if (end - pos < std::size_t(pr_.count_size)) fail(name, "truncated at vertex " + std::to_string(i));
      const double len = read_scalar(data + pos, pr_.count_size, pr_.count_kind, swap);
      pos += std::size_t(pr_.count_size);
      if (len < 0 || len * pr_.size > double(end - pos)) fail(name, "truncated at vertex " + std::to_string(i));
      pos += std::size_t(len) * std::size_t(pr_.size);
    }
    auto val = [&](const Property* p) {
      return read_scalar(data + offset[std::size_t(p - vertex.props.data())], p->size, p->kind, swap);
    };
    c.points[i] = Vec3(float(val(px)), float(val(py)), float(val(pz)));
    if (colour)
      c.rgba[i] = (pa ? to_u8(val(pa), pa->kind) : 255u) << 24 | to_u8(val(pr), pr->kind) << 16 |
                  to_u8(val(pg), pg->kind) << 8 | to_u8(val(pb), pb->kind);
    if (pl) {
      const double v = val(pl);
      c.labels[i] = std::isfinite(v) ? std::uint32_t(std::clamp(v, 0.0, 4294967295.0)) : 0u;
    }
  }
  return out;
}

}  // namespace geograsp::detail
