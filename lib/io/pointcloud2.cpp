// sensor_msgs/PointCloud2: layout checks, points in place or copied, and the
// ROS 1 wire format (little-endian; strings and arrays carry a uint32 length).
#include "geograsp/pointcloud2.hpp"

#include <cstring>
#include <limits>

#include "geograsp/errors.hpp"

namespace geograsp {
namespace {

std::size_t type_size(std::uint8_t datatype) {
  switch (datatype) {
    case PointField::int8: case PointField::uint8: return 1;
    case PointField::int16: case PointField::uint16: return 2;
    case PointField::int32: case PointField::uint32: case PointField::float32: return 4;
    case PointField::float64: return 8;
    default: return 0;
  }
}

bool host_is_little_endian() {
  const std::uint16_t one = 1;
  std::uint8_t first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// One coordinate from a point's bytes, in the message's byte order.
template <typename T>
T load(const std::uint8_t* p, bool swap) {
  std::uint8_t b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

// Bounds-checked reading of the ROS 1 serialization.
class Wire {
 public:
  Wire(const std::uint8_t* bytes, std::size_t size, const std::string& name) : p_(bytes), size_(size), name_(name) {}
  const std::uint8_t* take(std::size_t n, const char* what) {
    if (n > size_ - at_)
      throw InputError(name_, std::string("PointCloud2 ends inside ") + what + " (byte " + std::to_string(at_) +
                                  " of " + std::to_string(size_) + ")");
    const std::uint8_t* q = p_ + at_;
    at_ += n;
    return q;
  }
  std::uint32_t u32(const char* what) { return load<std::uint32_t>(take(4, what), !host_is_little_endian()); }
  std::uint8_t u8(const char* what) { return *take(1, what); }
  std::string str(const char* what) {
    const std::uint32_t n = u32(what);
    const std::uint8_t* s = take(n, what);
    return std::string(reinterpret_cast<const char*>(s), n);
  }
  std::size_t left() const { return size_ - at_; }

 private:
  const std::uint8_t* p_;
  std::size_t size_, at_ = 0;
  const std::string& name_;
};

const PointField* find_field(const PointCloud2Message& m, const char* name) {
  for (const PointField& f : m.fields)
    if (f.name == name) return &f;
  return nullptr;
}

}  // namespace

PointCloud2Points read_points(const PointCloud2Message& m, const std::string& name, const ReadLimits& limits) {
  const auto fail = [&](const std::string& problem) { throw InputError(name, "PointCloud2: " + problem); };
  if (m.height == 0 || m.width == 0)
    fail("the cloud is empty (width " + std::to_string(m.width) + ", height " + std::to_string(m.height) + ")");
  const std::uint64_t count = std::uint64_t(m.width) * m.height;
  if (limits.max_points > 0 && count > std::uint64_t(limits.max_points))
    fail(std::to_string(m.width) + " x " + std::to_string(m.height) + " points, more than input.max_points (" +
         std::to_string(limits.max_points) + ")");
  if (m.point_step == 0) fail("point_step is 0");
  if (std::uint64_t(m.row_step) < std::uint64_t(m.width) * m.point_step)
    fail("row_step " + std::to_string(m.row_step) + " is less than width x point_step (" +
         std::to_string(std::uint64_t(m.width) * m.point_step) + ")");
  const std::uint64_t expected = std::uint64_t(m.row_step) * m.height;
  if (m.data == nullptr || m.data_size != expected)
    fail("data holds " + std::to_string(m.data_size) + " bytes, row_step x height says " + std::to_string(expected));

  const PointField* xyz[3] = {find_field(m, "x"), find_field(m, "y"), find_field(m, "z")};
  for (int a = 0; a < 3; ++a) {
    const char* axis = a == 0 ? "x" : a == 1 ? "y" : "z";
    if (!xyz[a]) fail(std::string("no field ") + axis + " (geograsp reads x, y, z)");
    const PointField& f = *xyz[a];
    if (f.datatype != PointField::float32 && f.datatype != PointField::float64)
      fail(std::string("field ") + axis + " has datatype " + std::to_string(int(f.datatype)) +
           "; geograsp reads float32 (7) or float64 (8)");
    if (f.count == 0) fail(std::string("field ") + axis + " has count 0");
    if (std::uint64_t(f.offset) + type_size(f.datatype) > m.point_step)
      fail(std::string("field ") + axis + " at offset " + std::to_string(f.offset) + " ends beyond point_step " +
           std::to_string(m.point_step));
  }

  PointCloud2Points out;
  for (const PointField& f : m.fields) out.fields.push_back(f.name);
  const bool swap = m.is_bigendian == host_is_little_endian();
  const bool packed_float = xyz[0]->datatype == PointField::float32 && xyz[1]->datatype == PointField::float32 &&
                            xyz[2]->datatype == PointField::float32 && xyz[1]->offset == xyz[0]->offset + 4 &&
                            xyz[2]->offset == xyz[0]->offset + 8;
  const bool aligned = reinterpret_cast<std::uintptr_t>(m.data) % alignof(float) == 0 && m.point_step % 4 == 0 &&
                       xyz[0]->offset % 4 == 0;
  const bool rows_contiguous = m.height == 1 || std::uint64_t(m.row_step) == std::uint64_t(m.width) * m.point_step;
  out.view.count = std::size_t(count);
  out.view.width = m.width, out.view.height = m.height;
  if (packed_float && aligned && rows_contiguous && !swap) {
    out.view.xyz = reinterpret_cast<const float*>(m.data + xyz[0]->offset);
    out.view.stride = m.point_step / 4;
    return out;
  }
  out.copy.resize(std::size_t(count));
  std::size_t k = 0;
  for (std::uint32_t row = 0; row < m.height; ++row) {
    const std::uint8_t* r = m.data + std::size_t(row) * m.row_step;
    for (std::uint32_t col = 0; col < m.width; ++col, ++k) {
      const std::uint8_t* p = r + std::size_t(col) * m.point_step;
      for (int a = 0; a < 3; ++a)
        out.copy[k][a] = xyz[a]->datatype == PointField::float32 ? load<float>(p + xyz[a]->offset, swap)
                                                                 : float(load<double>(p + xyz[a]->offset, swap));
    }
  }
  out.view.xyz = out.copy.front().data();
  out.view.stride = 3;
  return out;
}

PointCloud2Message decode_pointcloud2(const std::uint8_t* bytes, std::size_t size, const std::string& name) {
  Wire w(bytes, size, name);
  PointCloud2Message m;
  w.u32("header.seq");
  m.stamp_sec = w.u32("header.stamp");
  m.stamp_nsec = w.u32("header.stamp");
  m.frame_id = w.str("header.frame_id");
  m.height = w.u32("height");
  m.width = w.u32("width");
  const std::uint32_t n_fields = w.u32("fields");
  // Each field takes at least 13 bytes: a count the bytes cannot back is refused before reserving.
  if (std::uint64_t(n_fields) * 13 > w.left())
    throw InputError(name, "PointCloud2 claims " + std::to_string(n_fields) + " fields in " +
                               std::to_string(w.left()) + " bytes");
  m.fields.reserve(n_fields);
  for (std::uint32_t i = 0; i < n_fields; ++i) {
    PointField f;
    f.name = w.str("a field name");
    f.offset = w.u32("a field offset");
    f.datatype = w.u8("a field datatype");
    f.count = w.u32("a field count");
    m.fields.push_back(std::move(f));
  }
  m.is_bigendian = w.u8("is_bigendian") != 0;
  m.point_step = w.u32("point_step");
  m.row_step = w.u32("row_step");
  m.data_size = w.u32("data");
  m.data = w.take(m.data_size, "data");
  w.u8("is_dense");
  return m;
}

LoadedCloud loaded_cloud(const PointCloud2Points& points, const PointCloud2Message& message, const std::string& name,
                         const std::string& format) {
  LoadedCloud l;
  l.path = name;
  l.format = format;
  l.fields = points.fields;
  l.cloud.points.resize(points.view.size());
  for (std::size_t i = 0; i < points.view.size(); ++i) l.cloud.points[i] = points.view[i];
  l.cloud.width = message.width;
  l.cloud.height = message.height;
  return l;
}

}  // namespace geograsp
