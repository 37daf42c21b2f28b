// ROS 1 bag files (format 2.0) as batch input, without ROS: the bag is read
// from its start, record by record and chunk by chunk, never through its index,
// so a recording cut short still gives every message before the cut.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "geograsp/cloud.hpp"
#include "geograsp/io.hpp"

namespace geograsp {

/// A compressed chunk of a bag: its data in the file, and its size decompressed.
struct BagChunk {
  std::string compression;  ///< "lz4" or "bz2"; empty: the message lies uncompressed in the file
  std::uint64_t offset = 0;
  std::uint32_t size = 0, raw_size = 0;
};

/// One message of a bag: where its bytes are, and what it is.
struct BagMessage {
  std::string topic;
  std::uint32_t stamp_sec = 0, stamp_nsec = 0;  ///< the record's receive time
  std::uint64_t index = 0;                      ///< its position among its topic's messages, from 0
  /// Its serialized bytes: offset and size in the file, or in `chunk` decompressed.
  std::uint64_t offset = 0;
  std::uint32_t size = 0;
  BagChunk chunk;
};

/// A chunk decompressed is at most this large (rosbag writes chunks of 768 kB, a
/// chunk holding one large cloud is that cloud's size): a larger claim is an error.
inline constexpr std::uint32_t kMaxBagChunkBytes = 1u << 28;

struct BagContents {
  std::vector<BagMessage> messages;           ///< those asked for, in file order
  std::map<std::string, std::string> topics;  ///< every topic seen -> its message type
  /// Empty, or where and why reading stopped ("byte N: ..."): the messages
  /// before that point are listed, none after it.
  std::string error;
};

/// True when the file starts as a ROS 1 bag does ("#ROSBAG V2.0").
bool is_bag_file(const std::string& path);

/// The messages on `topic` (every `every`-th one, from its first), read
/// without the bag's index; chunks uncompressed, lz4 (liblz4's frame format, as
/// rosbag writes it) or bz2 (libbz2), each decompressed as it is read (one at a
/// time in memory). Throws InputError when the file cannot be opened or is no bag.
BagContents scan_bag(const std::string& path, const std::string& topic, std::uint64_t every = 1);

/// One message's serialized bytes (where scan_bag found them; its chunk
/// decompressed again when it has one), at most as many as a cloud file within
/// `limits` may hold. Throws InputError.
std::string read_bag_message(const std::string& path, const BagMessage& message, const ReadLimits& limits = {});

/// One sensor_msgs/PointCloud2 message of a bag as a cloud (format
/// "rosbag/PointCloud2"; path, the bag's), with its header's frame and stamp.
struct BagCloud {
  LoadedCloud loaded;
  std::string frame_id;
  std::uint32_t stamp_sec = 0, stamp_nsec = 0;
};
/// Throws InputError(path, "message N on TOPIC: problem").
BagCloud read_bag_cloud(const std::string& path, const BagMessage& message, const ReadLimits& limits = {});

}  // namespace geograsp
