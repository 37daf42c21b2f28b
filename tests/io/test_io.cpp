// The readers against PCL's, in every format, and every kind of bad file.
#include <pcl/common/io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <atomic>
#include <random>
#include <thread>

#include <lzf.h>

#include "geograsp/errors.hpp"
#include "helpers.hpp"
#include "io/lzf.hpp"

using namespace geograsp;

namespace {

using test::read_bytes;
using test::TempDir;
using test::write_bytes;

bool same_point(const Vec3& a, const pcl::PointXYZ& b) {
  auto eq = [](float x, float y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  return eq(a.x(), b.x) && eq(a.y(), b.y) && eq(a.z(), b.z);
}

// Our reader and PCL's agree on every coordinate, and on the image grid.
void check_against_pcl(const std::string& path) {
  const LoadedCloud ours = read_cloud(path);
  pcl::PointCloud<pcl::PointXYZ> theirs;
  if (path.size() > 4 && path.substr(path.size() - 4) == ".ply")
    REQUIRE(pcl::io::loadPLYFile(path, theirs) == 0);
  else
    REQUIRE(pcl::io::loadPCDFile(path, theirs) == 0);
  REQUIRE(ours.cloud.size() == theirs.size());
  CHECK(ours.cloud.width == theirs.width);
  CHECK(ours.cloud.height == theirs.height);
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < theirs.size(); ++i) mismatches += !same_point(ours.cloud.points[i], theirs[i]);
  CHECK(mismatches == 0);
}

// The first line of the message, and that it names the file.
std::string error_of(const std::string& path) {
  try {
    read_cloud(path);
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find(path) == 0);
    CHECK(std::string(e.what()).find('\n') == std::string::npos);
    return e.problem();
  }
  return "";
}

const char* kHeader =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH %s\nHEIGHT %s\n"
    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS %s\nDATA %s\n";
std::string header(const std::string& w, const std::string& h, const std::string& n, const std::string& data) {
  char buf[512];
  std::snprintf(buf, sizeof buf, kHeader, w.c_str(), h.c_str(), n.c_str(), data.c_str());
  return buf;
}

}  // namespace

TEST_CASE("the shipped clouds read exactly as PCL reads them", "[io][pcl]") {
  for (const char* f : {"osd_learn0.pcd", "osd_learn33.pcd", "milk.pcd", "table_scene_mug_stereo_textured.pcd",
                        "gpd_table_mug.pcd", "haf_table1_zup.pcd", "haf_object1_zup.pcd"}) {
    INFO(f);
    check_against_pcl(test::sample(f));
  }
}

TEST_CASE("every PCD and PLY encoding PCL writes reads back exactly", "[io][pcl]") {
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZRGBL> cloud;
  REQUIRE(pcl::io::loadPCDFile(test::sample("osd_learn0.pcd"), cloud) == 0);
  const LoadedCloud reference = read_cloud(test::sample("osd_learn0.pcd"));
  REQUIRE(reference.cloud.labels.size() == cloud.size());
  pcl::PCDWriter w;
  REQUIRE(w.writeASCII(dir.file("a.pcd"), cloud, 8) == 0);
  REQUIRE(w.writeBinary(dir.file("b.pcd"), cloud) == 0);
  REQUIRE(w.writeBinaryCompressed(dir.file("c.pcd"), cloud) == 0);
  for (const char* f : {"a.pcd", "b.pcd", "c.pcd"}) {
    INFO(f);
    check_against_pcl(dir.file(f));
    const LoadedCloud c = read_cloud(dir.file(f));
    CHECK(c.cloud.organized());
    CHECK(c.cloud.labels == reference.cloud.labels);
  }
  // Normals and curvature are read past.
  pcl::PointCloud<pcl::PointXYZRGBNormal> with_normals;
  pcl::copyPointCloud(cloud, with_normals);
  REQUIRE(w.writeBinaryCompressed(dir.file("n.pcd"), with_normals) == 0);
  check_against_pcl(dir.file("n.pcd"));
  CHECK(read_cloud(dir.file("n.pcd")).cloud.rgba == reference.cloud.rgba);
  // PLY holds no NaN grid; write the finite points.
  pcl::PointCloud<pcl::PointXYZ> finite;
  for (const auto& p : cloud)
    if (std::isfinite(p.x)) finite.push_back(pcl::PointXYZ(p.x, p.y, p.z));
  REQUIRE(pcl::io::savePLYFileASCII(dir.file("a.ply"), finite) == 0);
  REQUIRE(pcl::io::savePLYFileBinary(dir.file("b.ply"), finite) == 0);
  for (const char* f : {"a.ply", "b.ply"}) {
    INFO(f);
    check_against_pcl(dir.file(f));
  }
}

TEST_CASE("PLY: big endian, other elements before the vertices, lists and colours", "[io]") {
  TempDir dir;
  std::string bin =
      "ply\nformat binary_big_endian 1.0\ncomment made by hand\nelement camera 1\nproperty float f\n"
      "element vertex 2\nproperty double x\nproperty double y\nproperty double z\nproperty list uchar int idx\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  auto be = [&](const void* p, int n) {
    const char* c = static_cast<const char*>(p);
    for (int i = n - 1; i >= 0; --i) bin += c[i];
  };
  const float f = 1.5f;
  be(&f, 4);
  for (double v : {0.25, -0.5}) {
    const double xyz[3] = {v, 2 * v, 1.0 + v};
    for (double x : xyz) be(&x, 8);
    bin += char(2);  // a list of two ints
    const std::int32_t items[2] = {7, 8};
    be(&items[0], 4);
    be(&items[1], 4);
    bin += char(10), bin += char(20), bin += char(30);
  }
  write_bytes(dir.file("be.ply"), bin);
  const LoadedCloud c = read_cloud(dir.file("be.ply"));
  REQUIRE(c.cloud.size() == 2);
  CHECK(c.cloud.points[1] == Vec3(-0.5f, -1.0f, 0.5f));
  CHECK(c.cloud.rgba[0] == 0xFF0A141Eu);
  CHECK(c.format == "ply/binary_big_endian");

  write_bytes(dir.file("a.ply"),
              "ply\r\nformat ascii 1.0\r\nelement face 1\r\nproperty list uchar int v\r\nelement vertex 2\r\n"
              "property float x\r\nproperty float y\r\nproperty float z\r\nproperty uint label\r\nend_header\r\n"
              "3 0 1 2\r\n1 2 3 4\r\n-1e-3 +5 nan 9\r\n");
  const LoadedCloud a = read_cloud(dir.file("a.ply"));
  REQUIRE(a.cloud.size() == 2);
  CHECK(a.cloud.points[0] == Vec3(1, 2, 3));
  CHECK(a.cloud.labels == std::vector<std::uint32_t>{4, 9});
  CHECK(std::isnan(a.cloud.points[1].z()));
}

TEST_CASE("the labelled output keeps the grid and reads in PCL", "[io][pcl]") {
  TempDir dir;
  const LoadedCloud in = read_cloud(test::sample("osd_learn0.pcd"));
  std::vector<std::uint32_t> labels(in.cloud.size());
  for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = std::uint32_t(i % 7);
  write_labelled_pcd(dir.file("l.pcd"), in.cloud, labels);
  pcl::PointCloud<pcl::PointXYZRGBL> theirs;
  REQUIRE(pcl::io::loadPCDFile(dir.file("l.pcd"), theirs) == 0);
  REQUIRE(theirs.size() == in.cloud.size());
  CHECK(theirs.width == 640);
  CHECK(theirs.height == 480);
  for (std::size_t i = 0; i < theirs.size(); i += 97) {
    CHECK(theirs[i].label == labels[i]);
    CHECK(same_point(in.cloud.points[i], pcl::PointXYZ(theirs[i].x, theirs[i].y, theirs[i].z)));
  }
  const LoadedCloud back = read_cloud(dir.file("l.pcd"));
  CHECK(back.cloud.labels == labels);
  CHECK(back.cloud.rgba == in.cloud.rgba);
}

TEST_CASE("bad files fail with one line that names the file", "[io][bad-input]") {
  TempDir dir;
  const std::string good = read_bytes(test::sample("milk.pcd"));  // binary_compressed
  const std::size_t data_at = good.find("DATA binary_compressed\n") + 23;

  CHECK(error_of(dir.file("missing.pcd")).find("No such file") != std::string::npos);
  CHECK(error_of(dir.path).find("is a directory") != std::string::npos);
  write_bytes(dir.file("empty.pcd"), "");
  CHECK(error_of(dir.file("empty.pcd")) == "empty file");

  std::mt19937 rng(1);
  std::string noise(4096, '\0');
  for (char& c : noise) c = char(rng());
  write_bytes(dir.file("noise.pcd"), noise);
  CHECK(error_of(dir.file("noise.pcd")).find("not a PCD or PLY file") != std::string::npos);

  // Truncated and corrupted compressed data.
  write_bytes(dir.file("trunc.pcd"), good.substr(0, data_at + 4000));
  CHECK(error_of(dir.file("trunc.pcd")).find("truncated") != std::string::npos);
  std::string corrupt = good;
  for (std::size_t i = data_at + 8; i < corrupt.size(); i += 13) corrupt[i] = char(corrupt[i] ^ 0x5A);
  write_bytes(dir.file("corrupt.pcd"), corrupt);
  try {
    const LoadedCloud c = read_cloud(dir.file("corrupt.pcd"));
    CHECK(c.cloud.size() == 13704);  // LZF has no checksum: garbage of the right size is all one can get
  } catch (const InputError& e) {
    CHECK(std::string(e.problem()).find("corrupted") != std::string::npos);
  }
  std::string bad_sizes = good;
  const std::uint32_t lie[2] = {100, 1u << 30};
  bad_sizes.replace(data_at, 8, reinterpret_cast<const char*>(lie), 8);
  write_bytes(dir.file("lie.pcd"), bad_sizes);
  CHECK(error_of(dir.file("lie.pcd")).find("unpacks to") != std::string::npos);

  // Headers that promise more than the file holds: refused before allocating.
  write_bytes(dir.file("huge.pcd"), header("1000000000", "1", "1000000000", "binary") + std::string(100000, '\0'));
  CHECK(error_of(dir.file("huge.pcd")).find("exceeds the limit") != std::string::npos);
  write_bytes(dir.file("big.pcd"), header("1000000", "1", "1000000", "binary") + std::string(100000, '\0'));
  CHECK(error_of(dir.file("big.pcd")).find("truncated") != std::string::npos);
  write_bytes(dir.file("grid.pcd"), header("100000", "100000", "10000000000", "binary"));
  CHECK(error_of(dir.file("grid.pcd")).find("exceeds the limit") != std::string::npos);
  write_bytes(dir.file("asc.pcd"), header("1000000", "1", "1000000", "ascii") + "1 2 3\n");
  CHECK(error_of(dir.file("asc.pcd")).find("truncated") != std::string::npos);
  write_bytes(dir.file("neg.pcd"), header("-5", "1", "-5", "ascii") + "1 2 3\n");
  CHECK(error_of(dir.file("neg.pcd")).find("WIDTH '-5' is not a non-negative integer") != std::string::npos);
  write_bytes(dir.file("zero.pcd"), header("0", "1", "0", "ascii"));
  CHECK(error_of(dir.file("zero.pcd")).find("empty") != std::string::npos);
  write_bytes(dir.file("mismatch.pcd"), header("3", "2", "5", "ascii"));
  CHECK(error_of(dir.file("mismatch.pcd")).find("differs") != std::string::npos);
  write_bytes(dir.file("comma.pcd"), header("1", "1", "1", "ascii") + "1,5 2 3\n");
  CHECK(error_of(dir.file("comma.pcd")).find("'1,5' is not a number") != std::string::npos);
  write_bytes(dir.file("short.pcd"), header("2", "1", "2", "ascii") + "1 2 3\n");
  CHECK(error_of(dir.file("short.pcd")).find("truncated") != std::string::npos);
  write_bytes(dir.file("noxyz.pcd"),
              "VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n");
  CHECK(error_of(dir.file("noxyz.pcd")).find("x, y and z") != std::string::npos);
  write_bytes(dir.file("nodata.pcd"), "VERSION 0.7\nFIELDS x y z\n");
  CHECK(error_of(dir.file("nodata.pcd")).find("no DATA") != std::string::npos);

  // PLY.
  write_bytes(dir.file("t.ply"),
              "ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty float x\nproperty float y\n"
              "property float z\nend_header\n" +
                  std::string(100, '\0'));
  CHECK(error_of(dir.file("t.ply")).find("truncated") != std::string::npos);
  write_bytes(dir.file("h.ply"),
              "ply\nformat ascii 1.0\nelement vertex 999999999999\nproperty float x\nproperty float y\n"
              "property float z\nend_header\n1 2 3\n");
  CHECK(error_of(dir.file("h.ply")).find("exceed the limit") != std::string::npos);
  write_bytes(dir.file("nv.ply"),
              "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int v\nend_header\n3 1 2 3\n");
  CHECK(error_of(dir.file("nv.ply")).find("no vertex element") != std::string::npos);
  write_bytes(dir.file("ne.ply"), "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n");
  CHECK(error_of(dir.file("ne.ply")).find("end_header") != std::string::npos);
}

TEST_CASE("our LZF decoder accepts and decodes exactly what liblzf does", "[io][bad-input]") {
  // The compressed blocks of the shipped binary_compressed clouds, whole, then
  // their first 64 kB (cut at a whole operation or not) with bytes changed.
  std::mt19937 rng(3);
  std::size_t blocks = 0;
  for (const char* path : {"data/samples/real/osd_learn33.pcd", "data/samples/real/table_scene_mug_stereo_textured.pcd",
                           "data/samples/objects/apple_on_side.pcd"}) {
    const std::string bytes = read_bytes(test::source_path(path));
    const std::string tag = "DATA binary_compressed\n";
    const std::size_t at = bytes.find(tag);
    REQUIRE(at != std::string::npos);
    const auto* block = reinterpret_cast<const unsigned char*>(bytes.data()) + at + tag.size();
    std::uint32_t compressed = 0, size = 0;
    std::memcpy(&compressed, block, 4);
    std::memcpy(&size, block + 4, 4);
    std::vector<unsigned char> stream(block + 8, block + 8 + compressed), ours(size), theirs(size);
    REQUIRE(detail::lzf_decompress(stream.data(), stream.size(), ours.data(), size));
    REQUIRE(::lzf_decompress(stream.data(), unsigned(stream.size()), theirs.data(), size) == size);
    REQUIRE(ours == theirs);
    ++blocks;
    stream.resize(std::min<std::size_t>(stream.size(), 65536));
    for (int trial = 0; trial < 300; ++trial) {
      std::vector<unsigned char> s = stream;
      s.resize(std::uniform_int_distribution<std::size_t>(1, s.size())(rng));
      for (int k = 0; k < trial % 4; ++k) s[rng() % s.size()] = static_cast<unsigned char>(rng());
      const std::size_t out_size = std::uniform_int_distribution<std::size_t>(1, 4 * s.size())(rng);
      std::vector<unsigned char> a(out_size), b(out_size);
      const bool ok = detail::lzf_decompress(s.data(), s.size(), a.data(), out_size);
      const unsigned got = ::lzf_decompress(s.data(), unsigned(s.size()), b.data(), unsigned(out_size));
      REQUIRE(ok == (got == out_size));
      if (ok) REQUIRE(a == b);
    }
  }
  CHECK(blocks == 3);
  // An empty stream decodes to nothing; a back-reference before the start fails.
  unsigned char none[1] = {0};
  CHECK_FALSE(detail::lzf_decompress(none, 0, none, 1));
  const unsigned char before[] = {0, 7, 0x20, 5};
  unsigned char out[16];
  CHECK_FALSE(detail::lzf_decompress(before, sizeof before, out, 4));
}

TEST_CASE("the point limit is configurable", "[io]") {
  CHECK_THROWS_AS(read_cloud(test::sample("milk.pcd"), {1000}), InputError);
  CHECK(read_cloud(test::sample("milk.pcd"), {13704}).cloud.size() == 13704);
}

// Issue 19: a cloud truncated and rewritten by another process while it is read
// gives the whole cloud or an InputError, never SIGBUS (the file used to be
// mapped: its pages vanished with the truncation).
TEST_CASE("a cloud rewritten while it is read: the cloud or an error, never a crash", "[io][bad-input]") {
  test::TempDir box;
  const std::string path = box.file("scene.pcd");
  const std::string bytes = test::read_bytes(test::sample("osd_learn33.pcd"));
  test::write_bytes(path, bytes);
  const std::size_t expected = geograsp::read_cloud(path).cloud.size();
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    std::mt19937 random(19);
    std::uniform_int_distribution<std::size_t> cut(0, bytes.size());
    while (!stop.load()) {
      // In place, as a careless tool would: truncate, then write the content again.
      REQUIRE(truncate(path.c_str(), off_t(cut(random))) == 0);
      std::FILE* f = std::fopen(path.c_str(), "r+b");
      REQUIRE(f);
      std::fwrite(bytes.data(), 1, bytes.size(), f);
      std::fclose(f);
    }
  });
  std::size_t whole = 0, errors = 0;
  for (int i = 0; i < 60; ++i) {
    try {
      const geograsp::LoadedCloud c = geograsp::read_cloud(path);
      CHECK(c.cloud.size() == expected);
      ++whole;
    } catch (const geograsp::InputError& e) {
      CHECK(std::string(e.what()).find(path) != std::string::npos);
      ++errors;
    }
  }
  stop.store(true);
  writer.join();
  CHECK(whole + errors == 60);
}
