// PCD reader (ascii, binary, binary_compressed). Every header value is checked
// against the bytes that follow before anything is allocated.
#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "io/io_detail.hpp"
#include "io/lzf.hpp"

namespace geograsp::detail {
namespace {

struct Field {
  std::string name;
  int size = 4;
  char type = 'F';
  std::uint64_t count = 1;
  std::size_t offset = 0;  // within a point (binary) / within a field column (compressed: see below)
};

[[noreturn]] void fail(const std::string& name, const std::string& problem) {
  throw InputError(name, problem);
}

std::uint64_t header_uint(const std::string& name, std::string_view key, const std::vector<std::string_view>& w,
                          std::size_t i) {
  if (i >= w.size()) fail(name, "PCD header: " + std::string(key) + " has no value");
  std::uint64_t v = 0;
  if (!parse_uint(w[i], v))
    fail(name, "PCD header: " + std::string(key) + " " + quote(w[i]) + " is not a non-negative integer");
  return v;
}

}  // namespace

// Fresh large allocations fault once per 4 kB page as they are first written,
// which costs more than the parsing on a virtual machine: ask for huge pages and
// fault the range in with one call (both only hints; ignored where unsupported).
void prefault(void* p, std::size_t bytes) {
  if (bytes < (std::size_t(1) << 20)) return;
  const std::size_t page = 4096;
  const std::uintptr_t lo = (reinterpret_cast<std::uintptr_t>(p) + page - 1) & ~(page - 1);
  const std::uintptr_t hi = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(page - 1);
  if (hi <= lo) return;
  ::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#ifdef MADV_POPULATE_WRITE
  ::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_POPULATE_WRITE);
#endif
}

LoadedCloud parse_pcd(std::string_view bytes, const std::string& name, const ReadLimits& limits) {
  LoadedCloud out;
  out.path = name;
  std::vector<Field> fields;
  std::vector<std::uint64_t> sizes, counts;
  std::vector<char> types;
  std::uint64_t width = 0, height = 1, points = 0;
  bool have_width = false, have_points = false, have_fields = false;
  std::string data;
  std::size_t pos = 0;
  std::string_view line;
  bool first = true;
  constexpr std::size_t kMaxHeader = 1 << 20;

  while (data.empty()) {
    if (pos > kMaxHeader || !next_line(bytes, pos, line))
      fail(name, first ? "empty file" : "not a PCD file: no DATA line in the header");
    if (line.empty() || line[0] == '#') continue;
    const auto w = split_words(line);
    if (w.empty()) continue;
    const std::string_view key = w[0];
    const bool known = key == "VERSION" || key == "FIELDS" || key == "SIZE" || key == "TYPE" || key == "COUNT" ||
                       key == "WIDTH" || key == "HEIGHT" || key == "VIEWPOINT" || key == "POINTS" || key == "DATA";
    if (!known) {
      if (first) fail(name, "not a PCD or PLY file (starts with " + quote(line) + ")");
      fail(name, "PCD header: unknown line " + quote(line));
    }
    first = false;
    if (key == "FIELDS") {
      have_fields = true;
      fields.clear();
      if (w.size() < 2) fail(name, "PCD header: FIELDS is empty");
      if (w.size() > 1025) fail(name, "PCD header: more than 1024 fields");
      for (std::size_t i = 1; i < w.size(); ++i) fields.push_back({std::string(w[i])});
    } else if (key == "SIZE" || key == "COUNT") {
      auto& dst = key == "SIZE" ? sizes : counts;
      dst.clear();
      for (std::size_t i = 1; i < w.size(); ++i) dst.push_back(header_uint(name, key, w, i));
    } else if (key == "TYPE") {
      types.clear();
      for (std::size_t i = 1; i < w.size(); ++i) {
        if (w[i].size() != 1 || (w[i][0] != 'F' && w[i][0] != 'I' && w[i][0] != 'U'))
          fail(name, "PCD header: TYPE " + quote(w[i]) + " is not F, I or U");
        types.push_back(w[i][0]);
      }
    } else if (key == "WIDTH") {
      width = header_uint(name, key, w, 1);
      have_width = true;
    } else if (key == "HEIGHT") {
      height = header_uint(name, key, w, 1);
    } else if (key == "POINTS") {
      points = header_uint(name, key, w, 1);
      have_points = true;
    } else if (key == "VIEWPOINT") {
      if (w.size() != 8) fail(name, "PCD header: VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz)");
      double v[7];
      for (int i = 0; i < 7; ++i)
        if (!parse_double(w[std::size_t(i) + 1], v[i]) || !std::isfinite(v[i]))
          fail(name, "PCD header: VIEWPOINT value " + quote(w[std::size_t(i) + 1]) + " is not a finite number");
      Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
      if (!(q.norm() > 1e-9)) fail(name, "PCD header: VIEWPOINT quaternion is zero");
      out.T_cloud_sensor = Eigen::Isometry3d::Identity();
      out.T_cloud_sensor.linear() = q.normalized().toRotationMatrix();
      out.T_cloud_sensor.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
      out.has_viewpoint = true;
    } else if (key == "DATA") {
      if (w.size() < 2 || (w[1] != "ascii" && w[1] != "binary" && w[1] != "binary_compressed"))
        fail(name, "PCD header: DATA must be ascii, binary or binary_compressed");
      data = std::string(w[1]);
    }
  }

  // The header, checked as a whole.
  if (!have_fields) fail(name, "PCD header: no FIELDS line");
  if (sizes.size() != fields.size() || types.size() != fields.size())
    fail(name, "PCD header: FIELDS, SIZE and TYPE have different lengths");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (counts.size() != fields.size()) fail(name, "PCD header: FIELDS and COUNT have different lengths");
  std::uint64_t point_size = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    Field& f = fields[i];
    if (sizes[i] != 1 && sizes[i] != 2 && sizes[i] != 4 && sizes[i] != 8)
      fail(name, "PCD header: field " + f.name + " has SIZE " + std::to_string(sizes[i]) + " (1, 2, 4 or 8 expected)");
    if (types[i] == 'F' && sizes[i] < 4)
      fail(name, "PCD header: float field " + f.name + " has SIZE " + std::to_string(sizes[i]));
    if (counts[i] < 1 || counts[i] > 100000)
      fail(name, "PCD header: field " + f.name + " has COUNT " + std::to_string(counts[i]));
    f.size = int(sizes[i]);
    f.type = types[i];
    f.count = counts[i];
    f.offset = std::size_t(point_size);
    point_size += sizes[i] * counts[i];
  }
  if (point_size > (1u << 20))
    fail(name, "PCD header: points of " + std::to_string(point_size) + " bytes (at most 1 MiB)");
  const Field *fx = nullptr, *fy = nullptr, *fz = nullptr, *frgb = nullptr, *flabel = nullptr;
  for (const Field& f : fields) {
    if (f.name == "x") fx = &f;
    if (f.name == "y") fy = &f;
    if (f.name == "z") fz = &f;
    if ((f.name == "rgb" || f.name == "rgba") && f.size == 4 && f.count == 1) frgb = &f;
    if (f.name == "label" && f.count == 1) flabel = &f;
    out.fields.push_back(f.name);
  }
  if (!fx || !fy || !fz) fail(name, "PCD header: fields x, y and z are required");
  for (const Field* f : {fx, fy, fz})
    if (f->type != 'F' || f->count != 1) fail(name, "PCD header: field " + f->name + " must be a single float");
  if (!have_width) fail(name, "PCD header: no WIDTH line");
  if (width == 0) fail(name, "PCD header: WIDTH 0: the cloud is empty");
  if (height == 0) fail(name, "PCD header: HEIGHT 0: the cloud is empty");
  const std::uint64_t cap = std::uint64_t(limits.max_points);
  if (width > cap || height > cap || width * height > cap)
    fail(name, "PCD header: WIDTH x HEIGHT = " + std::to_string(width) + " x " + std::to_string(height) +
                   " exceeds the limit of " + std::to_string(cap) + " points (input.max_points)");
  if (!have_points) points = width * height;
  if (points != width * height)
    fail(name, "PCD header: POINTS " + std::to_string(points) +
                   " differs from WIDTH x HEIGHT = " + std::to_string(width * height));
  out.cloud.width = std::uint32_t(width);
  out.cloud.height = std::uint32_t(height);
  out.format = "pcd/" + data;

  const std::size_t n = std::size_t(points);
  const std::size_t remaining = bytes.size() - pos;
  const auto* base = reinterpret_cast<const unsigned char*>(bytes.data()) + pos;

  // Where field f of point i lives, for the two binary layouts.
  std::unique_ptr<char[]> decompressed;  // not zero-filled: written once by the decompressor
  const unsigned char* block = base;
  bool columns = false;  // binary_compressed stores each field as a column
  if (data == "binary") {
    if (remaining / point_size < n)
      fail(name, "truncated: the header promises " + std::to_string(n) + " points (" + std::to_string(n * point_size) +
                     " bytes) but " + std::to_string(remaining) + " bytes follow");
  } else if (data == "binary_compressed") {
    if (remaining < 8) fail(name, "truncated: no compressed block after the header");
    std::uint32_t compressed = 0, uncompressed = 0;
    std::memcpy(&compressed, base, 4);
    std::memcpy(&uncompressed, base + 4, 4);
    if (std::uint64_t(uncompressed) != std::uint64_t(n) * point_size)
      fail(name, "corrupted: the compressed block unpacks to " + std::to_string(uncompressed) +
                     " bytes but the header implies " + std::to_string(std::uint64_t(n) * point_size));
    if (compressed > remaining - 8)
      fail(name, "truncated: the compressed block claims " + std::to_string(compressed) + " bytes but " +
                     std::to_string(remaining - 8) + " follow");
    // LZF encodes at most 264 bytes in 3: a larger claim is a lie.
    if (std::uint64_t(uncompressed) > std::uint64_t(compressed) * 90 + 1024)
      fail(name, "corrupted: " + std::to_string(compressed) + " compressed bytes cannot unpack to " +
                     std::to_string(uncompressed));
    decompressed.reset(new char[uncompressed]);
    prefault(decompressed.get(), uncompressed);
    if (!lzf_decompress(base + 8, compressed, reinterpret_cast<unsigned char*>(decompressed.get()), uncompressed))
      fail(name, "corrupted: the compressed block does not decompress");
    block = reinterpret_cast<const unsigned char*>(decompressed.get());
    columns = true;
  }

  Cloud& c = out.cloud;
  auto reserve = [](auto& v, std::size_t count) {
    v.reserve(count);
    prefault(v.data(), count * sizeof(v[0]));
    v.resize(count);
  };
  reserve(c.points, n);
  if (frgb) reserve(c.rgba, n);
  if (flabel) reserve(c.labels, n);

  if (data == "ascii") {
    std::uint64_t values = 0;
    for (const Field& f : fields) values += f.count;
    if (remaining / (2 * values) + 1 < n)
      fail(name, "truncated: the header promises " + std::to_string(n) + " points but only " +
                     std::to_string(remaining) + " bytes follow");
    std::vector<double> row(values);
    std::vector<std::size_t> first_value(fields.size());
    for (std::size_t f = 0, v = 0; f < fields.size(); v += fields[f].count, ++f) first_value[f] = v;
    const std::size_t ix = first_value[std::size_t(fx - fields.data())],
                      iy = first_value[std::size_t(fy - fields.data())],
                      iz = first_value[std::size_t(fz - fields.data())];
    std::size_t i = 0, line_no = 0;
    while (next_line(bytes, pos, line)) {
      ++line_no;
      const auto w = split_words(line);
      if (w.empty()) continue;
      if (i == n) fail(name, "more data lines than the " + std::to_string(n) + " points of the header");
      if (w.size() != values)
        fail(name, "data line " + std::to_string(line_no) + ": " + std::to_string(w.size()) + " values, expected " +
                       std::to_string(values));
      for (std::size_t v = 0; v < values; ++v)
        if (!parse_double(w[v], row[v]))
          fail(name, "data line " + std::to_string(line_no) + ": " + quote(w[v]) + " is not a number");
      c.points[i] = Vec3(float(row[ix]), float(row[iy]), float(row[iz]));
      if (frgb) {
        const double v = row[first_value[std::size_t(frgb - fields.data())]];
        if (frgb->type == 'F') {
          const float fv = float(v);
          std::memcpy(&c.rgba[i], &fv, 4);
        } else {
          c.rgba[i] = std::uint32_t(std::clamp(v, 0.0, 4294967295.0));
        }
      }
      if (flabel)
        c.labels[i] =
            std::uint32_t(std::clamp(row[first_value[std::size_t(flabel - fields.data())]], 0.0, 4294967295.0));
      ++i;
    }
    if (i < n) fail(name, "truncated: " + std::to_string(i) + " of the header's " + std::to_string(n) + " points");
    return out;
  }

  // Field f of point i is at start(f) + i * step(f), in either binary layout.
  const auto start = [&](const Field& f) { return columns ? block + f.offset * n : block + f.offset; };
  const auto step = [&](const Field& f) { return columns ? std::size_t(f.size) * f.count : point_size; };
  const auto is = [](const Field* f, char type, int size) { return f->type == type && f->size == size; };
  // The common cases, float x y z, 32-bit colour and unsigned 32-bit labels, are
  // copied straight; any other type converted.
  const unsigned char *px = start(*fx), *py = start(*fy), *pz = start(*fz);
  const std::size_t sx = step(*fx), sy = step(*fy), sz = step(*fz);
  if (is(fx, 'F', 4) && is(fy, 'F', 4) && is(fz, 'F', 4)) {
    for (std::size_t i = 0; i < n; ++i) {
      float xyz[3];
      std::memcpy(&xyz[0], px + i * sx, 4);
      std::memcpy(&xyz[1], py + i * sy, 4);
      std::memcpy(&xyz[2], pz + i * sz, 4);
      c.points[i] = Vec3(xyz[0], xyz[1], xyz[2]);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i)
      c.points[i] = Vec3(float(read_scalar(px + i * sx, fx->size, 'F')), float(read_scalar(py + i * sy, fy->size, 'F')),
                         float(read_scalar(pz + i * sz, fz->size, 'F')));
  }
  if (frgb) {
    const unsigned char* p = start(*frgb);
    const std::size_t st = step(*frgb);
    for (std::size_t i = 0; i < n; ++i) c.rgba[i] = read_bits32(p + i * st);
  }
  if (flabel) {
    const unsigned char* p = start(*flabel);
    const std::size_t st = step(*flabel);
    if (is(flabel, 'U', 4)) {
      for (std::size_t i = 0; i < n; ++i) std::memcpy(&c.labels[i], p + i * st, 4);
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        const double v = read_scalar(p + i * st, flabel->size, flabel->type);
        c.labels[i] = std::isfinite(v) ? std::uint32_t(std::clamp(v, 0.0, 4294967295.0)) : 0u;
      }
    }
  }
  return out;
}

}  // namespace geograsp::detail
