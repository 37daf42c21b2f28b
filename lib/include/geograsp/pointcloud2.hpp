// ROS's sensor_msgs/PointCloud2 without ROS: a message's layout checked against
// its data before anything is read, its points read in place where the layout
// allows, and the message decoded from its ROS 1 serialized bytes (bag files).
// The ROS node and the bag reader share it; a ROS 2 adapter can fill the same
// struct from its own message type.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "geograsp/cloud.hpp"
#include "geograsp/io.hpp"

namespace geograsp {

/// sensor_msgs/PointField: a named value at `offset` bytes into each point.
struct PointField {
  enum Type : std::uint8_t { int8 = 1, uint8 = 2, int16 = 3, uint16 = 4, int32 = 5, uint32 = 6, float32 = 7, float64 = 8 };
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;
  std::uint32_t count = 1;
};

/// A PointCloud2 message as the wire has it; `data` is not owned.
struct PointCloud2Message {
  std::string frame_id;
  std::uint32_t stamp_sec = 0, stamp_nsec = 0;
  std::uint32_t height = 0, width = 0;
  std::vector<PointField> fields;
  bool is_bigendian = false;
  std::uint32_t point_step = 0, row_step = 0;
  const std::uint8_t* data = nullptr;
  std::size_t data_size = 0;
};

/// A message's points: `view` reads the message's own bytes when x, y and z are
/// consecutive float32 values in the host's byte order, 4-byte aligned, with no
/// padding between rows; otherwise it reads `copy`. Either way the message's
/// data must outlive the view. Invalid points (NaN) are kept: an organized
/// cloud keeps its image grid.
struct PointCloud2Points {
  PointsView view;
  std::vector<Vec3> copy;
  std::vector<std::string> fields;  ///< the message's field names, in its order
  bool in_place() const { return copy.empty() && view.count > 0; }
};

/// Checks the layout (fields x, y, z of float32 or float64 inside the point,
/// point_step and row_step consistent, data size == row_step * height, at most
/// limits.max_points points) and reads the points. Throws InputError(name, problem):
/// nothing is allocated from a claim the data does not back.
PointCloud2Points read_points(const PointCloud2Message& message, const std::string& name,
                              const ReadLimits& limits = {});

/// Decodes a ROS 1 serialized sensor_msgs/PointCloud2; the result's data points
/// into `bytes`. Throws InputError(name, problem) for bytes that are not one.
PointCloud2Message decode_pointcloud2(const std::uint8_t* bytes, std::size_t size, const std::string& name);

/// A message's points as a cloud file would give them ("rosbag/PointCloud2" or the
/// `format` given): a copy of the points with the image grid, and the field names.
LoadedCloud loaded_cloud(const PointCloud2Points& points, const PointCloud2Message& message, const std::string& name,
                         const std::string& format);

}  // namespace geograsp
