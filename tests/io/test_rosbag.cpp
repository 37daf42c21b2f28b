// sensor_msgs/PointCloud2 and ROS 1 bags, read without ROS: a bag written by
// Debian's python3-rosbag (tests/io/data/make_bag.py), its every truncation,
// and PointCloud2 layouts good and hostile.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <set>

#include "eval/batch.hpp"
#include "geograsp/errors.hpp"
#include "geograsp/pointcloud2.hpp"
#include "geograsp/rosbag.hpp"
#include "helpers.hpp"
#include "io/io_detail.hpp"

using namespace geograsp;
using namespace test;

namespace {

const std::string kBag = source_path("tests/io/data/three_clouds.bag");

// A message of `n` points, x y z float32 and `pad` bytes after them.
struct Msg {
  std::vector<std::uint8_t> bytes;
  PointCloud2Message m;
  Msg(std::uint32_t width, std::uint32_t height, std::uint32_t pad = 4) {
    m.width = width, m.height = height;
    m.fields = {{"x", 0, PointField::float32, 1}, {"y", 4, PointField::float32, 1}, {"z", 8, PointField::float32, 1}};
    m.point_step = 12 + pad;
    m.row_step = m.point_step * width;
    bytes.assign(std::size_t(m.row_step) * height, 0);
    for (std::uint32_t k = 0; k < width * height; ++k) {
      const float v[3] = {float(k), -float(k), 1.0f};
      std::memcpy(bytes.data() + std::size_t(k) * m.point_step, v, sizeof v);
    }
    m.data = bytes.data(), m.data_size = bytes.size();
  }
};

}  // namespace

TEST_CASE("a bag written by rosbag is read without ROS, message by message", "[io][rosbag]") {
  REQUIRE(is_bag_file(kBag));
  CHECK_FALSE(is_bag_file(sample("milk.pcd")));
  const BagContents bag = scan_bag(kBag, "/cloud");
  CHECK(bag.error.empty());
  CHECK(bag.topics.at("/cloud") == "sensor_msgs/PointCloud2");
  CHECK(bag.topics.at("/chatter") == "std_msgs/String");
  REQUIRE(bag.messages.size() == 3);
  for (std::uint32_t m = 0; m < 3; ++m) {
    const BagMessage& msg = bag.messages[m];
    CHECK(msg.index == m);
    CHECK(msg.stamp_sec == 200 + m);
    const BagCloud c = read_bag_cloud(kBag, msg);
    CHECK(c.stamp_sec == 100 + m);
    CHECK(c.frame_id == "camera");
    CHECK(c.loaded.format == "rosbag/PointCloud2");
    CHECK(c.loaded.fields == std::vector<std::string>{"x", "y", "z", "rgb"});
    REQUIRE(c.loaded.cloud.width == 5);
    REQUIRE(c.loaded.cloud.height == 4);
    REQUIRE(c.loaded.cloud.size() == 20);
    CHECK(std::isnan(c.loaded.cloud.points[3].x()));  // invalid pixels kept: the grid stays whole
    CHECK(c.loaded.cloud.points[7].x() == Approx(0.07f));
    CHECK(c.loaded.cloud.points[7].y() == Approx(-0.14f));
    CHECK(c.loaded.cloud.points[7].z() == Approx(0.5f + 0.1f * float(m)));
  }
  const BagContents every2 = scan_bag(kBag, "/cloud", 2);
  REQUIRE(every2.messages.size() == 2);
  CHECK(every2.messages[1].index == 2);
  CHECK(scan_bag(kBag, "/nothing").messages.empty());
}

TEST_CASE("batch inputs from a bag: one per message, the damage last, the topic required", "[io][rosbag]") {
  CHECK_THROWS_WITH(expand_inputs({kBag}), Catch::Contains("needs --topic") && Catch::Contains("/cloud"));
  CHECK_THROWS_WITH(expand_inputs({kBag}, {"/chatter", 1}), Catch::Contains("std_msgs/String"));
  CHECK_THROWS_WITH(expand_inputs({kBag}, {"/camera", 1}), Catch::Contains("no topic /camera"));
  const auto in = expand_inputs({kBag}, {"/cloud", 1});
  REQUIRE(in.size() == 3);
  CHECK(in[2].bag->index == 2);
  CHECK(in[0].key() != in[1].key());
  const nlohmann::json record = {{"input", {{"path", kBag}, {"topic", "/cloud"}, {"message_index", 1}}}};
  CHECK(record_key(record) == in[1].key());

  TempDir dir;
  const std::string bytes = read_bytes(kBag);
  write_bytes(dir.file("cut.bag"), bytes.substr(0, bytes.size() * 2 / 3));
  const auto cut = expand_inputs({dir.file("cut.bag")}, {"/cloud", 1});
  REQUIRE(cut.size() >= 2);
  CHECK_FALSE(cut.back().error.empty());
  for (std::size_t i = 0; i + 1 < cut.size(); ++i) CHECK_NOTHROW(read_bag_cloud(cut[i].path, *cut[i].bag));
}

TEST_CASE("a bag cut at any byte gives the messages before the cut, then says where it stopped", "[io][rosbag][bad-input]") {
  const std::string bytes = read_bytes(kBag);
  const BagContents whole = detail::scan_bag_bytes(bytes, "/cloud", 1);
  REQUIRE(whole.messages.size() == 3);
  std::size_t prev = 0;
  for (std::size_t n = 13; n < bytes.size(); n += 7) {
    const std::string cut = bytes.substr(0, n);
    const BagContents b = detail::scan_bag_bytes(cut, "/cloud", 1);
    INFO(n);
    CHECK_FALSE(b.error.empty());
    REQUIRE(b.messages.size() <= 3);
    CHECK(b.messages.size() >= prev);  // more bytes, never fewer messages
    prev = b.messages.size();
    for (std::size_t i = 0; i < b.messages.size(); ++i) {
      CHECK(b.messages[i].offset == whole.messages[i].offset);  // a prefix of the whole bag's
      CHECK(b.messages[i].offset + b.messages[i].size <= n);
    }
  }
  CHECK(prev == 3);
  CHECK_THROWS_AS(detail::scan_bag_bytes("#ROSBAG V1.2\n", "/cloud", 1), std::invalid_argument);
  // A flipped byte anywhere: an error or the same messages, never a crash.
  for (std::size_t at = 13; at < bytes.size(); at += 97) {
    std::string bad = bytes;
    bad[at] = char(bad[at] ^ 0x5a);
    CHECK_NOTHROW(detail::scan_bag_bytes(bad, "/cloud", 1));
  }
}

TEST_CASE("lz4 and bz2 bags give the same messages, and a cut or damaged chunk stops the reading", "[io][rosbag][bad-input]") {
  const BagContents plain = scan_bag(kBag, "/cloud");
  for (const char* kind : {"lz4", "bz2"}) {
    INFO(kind);
    const std::string path = source_path(std::string("tests/io/data/three_clouds_") + kind + ".bag");
    const BagContents bag = scan_bag(path, "/cloud");
    CHECK(bag.error.empty());
    REQUIRE(bag.messages.size() == 3);
    std::set<std::uint64_t> chunks;
    for (std::size_t m = 0; m < 3; ++m) {
      CHECK(bag.messages[m].chunk.compression == kind);
      chunks.insert(bag.messages[m].chunk.offset);
      CHECK(read_bag_message(path, bag.messages[m]) == read_bag_message(kBag, plain.messages[m]));
      CHECK(read_bag_cloud(path, bag.messages[m]).loaded.cloud.points[7] ==
            read_bag_cloud(kBag, plain.messages[m]).loaded.cloud.points[7]);
    }
    CHECK(chunks.size() == 3);  // a chunk each (make_bag.py)
    // Cut anywhere: a prefix of the messages, each readable, and an error.
    const std::string bytes = read_bytes(path);
    std::size_t prev = 0;
    for (std::size_t n = 13; n < bytes.size(); n += 11) {
      const std::string cut = bytes.substr(0, n);
      const BagContents b = detail::scan_bag_bytes(cut, "/cloud", 1);
      CHECK_FALSE(b.error.empty());
      CHECK(b.messages.size() >= prev);
      prev = b.messages.size();
      for (const BagMessage& m : b.messages) {
        std::string got;
        CHECK(detail::bag_message_bytes(cut, m, got));
        CHECK(got.size() == m.size);
      }
    }
    CHECK(prev == 3);
    // A flipped byte inside the first chunk's data: it does not decompress, or decompresses to
    // what a scan can still judge; never a crash.
    const std::uint64_t first = bag.messages[0].chunk.offset;
    for (std::uint64_t at = first; at < first + bag.messages[0].chunk.size; at += 5) {
      std::string bad = bytes;
      bad[at] = char(bad[at] ^ 0x41);
      const BagContents b = detail::scan_bag_bytes(bad, "/cloud", 1);
      if (b.messages.size() < 3) CHECK_FALSE(b.error.empty());
    }
  }
}

TEST_CASE("PointCloud2: padded float32 points are read in place, other layouts copied", "[io][rosbag]") {
  Msg padded(4, 3);
  const PointCloud2Points p = read_points(padded.m, "msg");
  CHECK(p.in_place());
  CHECK(p.view.xyz == reinterpret_cast<const float*>(padded.bytes.data()));
  CHECK(p.view.stride == 4);
  CHECK(p.view.organized());
  CHECK(p.view[5] == Vec3(5, -5, 1));

  Msg packed(6, 1, 0);
  packed.m.is_bigendian = true;  // not the host's order: copied, bytes swapped
  for (std::size_t k = 0; k < packed.bytes.size(); k += 4) std::swap(packed.bytes[k], packed.bytes[k + 3]),
                                                           std::swap(packed.bytes[k + 1], packed.bytes[k + 2]);
  const PointCloud2Points swapped = read_points(packed.m, "msg");
  CHECK_FALSE(swapped.in_place());
  CHECK(swapped.view[4] == Vec3(4, -4, 1));

  // x, y, z as float64 in any order behind another field.
  PointCloud2Message m;
  m.width = 2, m.height = 1, m.point_step = 28, m.row_step = 56;
  m.fields = {{"rgb", 0, PointField::float32, 1}, {"z", 4, PointField::float64, 1},
              {"x", 12, PointField::float64, 1}, {"y", 20, PointField::float64, 1}};
  std::vector<std::uint8_t> data(56, 0);
  for (int k = 0; k < 2; ++k) {
    const double z = 0.5 + k, x = 0.25 * k, y = -1.0;
    std::memcpy(&data[std::size_t(28 * k + 4)], &z, 8);
    std::memcpy(&data[std::size_t(28 * k + 12)], &x, 8);
    std::memcpy(&data[std::size_t(28 * k + 20)], &y, 8);
  }
  m.data = data.data(), m.data_size = data.size();
  const PointCloud2Points f64 = read_points(m, "msg");
  CHECK_FALSE(f64.in_place());
  CHECK(f64.view[1] == Vec3(0.25f, -1.0f, 1.5f));
  CHECK(f64.fields == std::vector<std::string>{"rgb", "z", "x", "y"});
}

TEST_CASE("PointCloud2: inconsistent layouts are refused in one line, before any allocation", "[io][rosbag][bad-input]") {
  const auto refused = [](const PointCloud2Message& m, const std::string& words) {
    INFO(words);
    CHECK_THROWS_WITH(read_points(m, "cloud_in", {1000}), Catch::StartsWith("cloud_in: PointCloud2: ") &&
                                                             Catch::Contains(words));
  };
  Msg ok(4, 3);
  CHECK_NOTHROW(read_points(ok.m, "cloud_in", {1000}));
  { Msg a(4, 3); a.m.fields.pop_back(); refused(a.m, "no field z"); }
  { Msg a(4, 3); a.m.fields[1].datatype = PointField::int16; refused(a.m, "datatype 3"); }
  { Msg a(4, 3); a.m.fields[2].offset = 14; refused(a.m, "beyond point_step"); }
  { Msg a(4, 3); a.m.row_step = 10; refused(a.m, "row_step 10"); }
  { Msg a(4, 3); a.m.data_size -= 1; refused(a.m, "row_step x height"); }
  { Msg a(4, 3); a.m.point_step = 0; refused(a.m, "point_step is 0"); }
  { Msg a(4, 3); a.m.height = 0; refused(a.m, "empty"); }
  { Msg a(4, 3); a.m.width = 100000, a.m.height = 100000; refused(a.m, "more than input.max_points"); }
  { Msg a(4, 3); a.m.width = 0xffffffffu, a.m.height = 0xffffffffu, a.m.row_step = 0xffffffffu;
    CHECK_THROWS_AS(read_points(a.m, "cloud_in"), InputError); }  // claims 1.8e19 points: no allocation
}

TEST_CASE("PointCloud2 messages decode from their ROS 1 bytes, truncated ones do not", "[io][rosbag][bad-input]") {
  const BagContents bag = scan_bag(kBag, "/cloud");
  const std::string bytes = read_bag_message(kBag, bag.messages[0]);
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  const PointCloud2Message m = decode_pointcloud2(data, bytes.size(), "m");
  CHECK(m.width == 5);
  CHECK(m.point_step == 16);
  CHECK(m.data_size == 320);
  CHECK(m.data >= data);
  CHECK(m.data + m.data_size <= data + bytes.size());
  for (std::size_t n = 0; n < bytes.size(); ++n) CHECK_THROWS_AS(decode_pointcloud2(data, n, "m"), InputError);
}
