// Outputs respect what their path names: a regular file is replaced atomically,
// a symlink is written through, devices, FIFOs and sockets in place, stdout as
// stdout; directories and block devices are refused. Everything happens in a
// temporary folder: device nodes are made there (when the test runs as root),
// never touched in /dev.
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <thread>

#include "geograsp/errors.hpp"
#include "geograsp/io.hpp"
#include "helpers.hpp"

namespace {

using test::read_bytes;

mode_t kind_of(const std::string& path) {
  struct stat st {};
  REQUIRE(::lstat(path.c_str(), &st) == 0);
  return st.st_mode & S_IFMT;
}

// Reads a FIFO to its end on another thread.
struct FifoReader {
  std::string got;
  std::thread thread;
  explicit FifoReader(const std::string& path) {
    thread = std::thread([this, path] { got = read_bytes(path); });
  }
  std::string finish() {
    thread.join();
    return got;
  }
};

std::string cli_output(const std::string& args) {
  test::TempDir tmp;
  const std::string cmd = std::string(GEOGRASP_CLI) + " " + args + " > " + tmp.file("out") + " 2> " + tmp.file("err");
  const int raw = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(raw));
  INFO(read_bytes(tmp.file("err")));
  REQUIRE(WEXITSTATUS(raw) == 0);
  return read_bytes(tmp.file("out"));
}

}  // namespace

TEST_CASE("output: a regular file is replaced atomically and keeps its mode", "[io][output]") {
  test::TempDir tmp;
  const std::string path = tmp.file("out.json");
  geograsp::write_output(path, "first");
  CHECK(read_bytes(path) == "first");
  REQUIRE(::chmod(path.c_str(), 0640) == 0);
  struct stat before {};
  ::stat(path.c_str(), &before);
  geograsp::write_output(path, "second, longer");
  struct stat after {};
  ::stat(path.c_str(), &after);
  CHECK(read_bytes(path) == "second, longer");
  CHECK((after.st_mode & 07777) == 0640);
  CHECK(after.st_ino != before.st_ino);  // a new file renamed over the old one: never half-written
  // No temporary file is left beside it.
  CHECK(std::system(("test $(ls -A " + tmp.path + " | wc -l) -eq 1").c_str()) == 0);
}

TEST_CASE("output: a symlink is written through, and the link stays a link", "[io][output]") {
  test::TempDir tmp;
  test::write_bytes(tmp.file("target.json"), "old");
  REQUIRE(::symlink("target.json", tmp.file("link.json").c_str()) == 0);  // relative, as users make them
  geograsp::write_output(tmp.file("link.json"), "new");
  CHECK(kind_of(tmp.file("link.json")) == S_IFLNK);
  CHECK(read_bytes(tmp.file("target.json")) == "new");

  SECTION("a chain of links and a dangling link create or replace the final target") {
    REQUIRE(::symlink("link.json", tmp.file("link2.json").c_str()) == 0);
    geograsp::write_output(tmp.file("link2.json"), "via two");
    CHECK(kind_of(tmp.file("link2.json")) == S_IFLNK);
    CHECK(kind_of(tmp.file("link.json")) == S_IFLNK);
    CHECK(read_bytes(tmp.file("target.json")) == "via two");
    REQUIRE(::symlink(tmp.file("made.json").c_str(), tmp.file("dangling.json").c_str()) == 0);
    geograsp::write_output(tmp.file("dangling.json"), "made");
    CHECK(kind_of(tmp.file("dangling.json")) == S_IFLNK);
    CHECK(kind_of(tmp.file("made.json")) == S_IFREG);
    CHECK(read_bytes(tmp.file("made.json")) == "made");
  }
}

TEST_CASE("output: a FIFO is written in place and its reader gets the bytes", "[io][output]") {
  test::TempDir tmp;
  const std::string fifo = tmp.file("pipe");
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  FifoReader reader(fifo);
  const std::string text(200000, 'x');  // more than a pipe's buffer
  geograsp::write_output(fifo, text);
  CHECK(reader.finish() == text);
  CHECK(kind_of(fifo) == S_IFIFO);
}

TEST_CASE("output: a Unix socket is connected to and written", "[io][output]") {
  test::TempDir tmp;
  const std::string path = tmp.file("sock");
  const int server = ::socket(AF_UNIX, SOCK_STREAM, 0);
  REQUIRE(server >= 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::snprintf(address.sun_path, sizeof(address.sun_path), "%s", path.c_str());
  REQUIRE(::bind(server, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0);
  REQUIRE(::listen(server, 1) == 0);
  std::string got;
  std::thread accept_thread([&] {
    const int c = ::accept(server, nullptr, nullptr);
    char buf[4096];
    for (ssize_t n; (n = ::read(c, buf, sizeof buf)) > 0;) got.append(buf, std::size_t(n));
    ::close(c);
  });
  geograsp::write_output(path, "{\"schema\": \"geograsp/1\"}");
  accept_thread.join();
  ::close(server);
  CHECK(got == "{\"schema\": \"geograsp/1\"}");
  CHECK(kind_of(path) == S_IFSOCK);
}

TEST_CASE("output: character devices are written in place, block devices and directories refused",
          "[io][output]") {
  test::TempDir tmp;
  CHECK_THROWS_WITH(geograsp::write_output(tmp.path, "x"), Catch::Contains("is a directory"));
  CHECK_THROWS_AS(geograsp::open_output_stream(tmp.path, false), geograsp::InputError);
  // Device nodes of our own in the temporary folder (needs CAP_MKNOD: root).
  const std::string null_dev = tmp.file("null");
  if (::mknod(null_dev.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) {
    WARN("not root: no device node of our own to test against (" << std::strerror(errno) << ")");
    return;
  }
  geograsp::write_output(null_dev, "discarded");
  CHECK(kind_of(null_dev) == S_IFCHR);  // the device is still a device
  // A block device number reserved for local use (240:0, nothing behind it): refused before any open.
  const std::string block = tmp.file("block");
  REQUIRE(::mknod(block.c_str(), S_IFBLK | 0600, makedev(240, 0)) == 0);
  CHECK_THROWS_WITH(geograsp::write_output(block, "x"), Catch::Contains("block device"));
  CHECK_THROWS_WITH(geograsp::open_output_stream(block, false), Catch::Contains("block device"));
  CHECK(kind_of(block) == S_IFBLK);
  // A symlink to the device writes to the device, and both stay what they were.
  REQUIRE(::symlink(null_dev.c_str(), tmp.file("to-null").c_str()) == 0);
  geograsp::write_output(tmp.file("to-null"), "discarded");
  CHECK(kind_of(tmp.file("to-null")) == S_IFLNK);
  CHECK(kind_of(null_dev) == S_IFCHR);
}

TEST_CASE("output: an unwritable folder fails with the path named", "[io][output][bad-input]") {
  CHECK_THROWS_WITH(geograsp::write_output("/nonexistent-geograsp-dir/out.json", "x"),
                    Catch::Contains("/nonexistent-geograsp-dir/out.json"));
  CHECK_THROWS_WITH(geograsp::write_output("", "x"), Catch::Contains("empty output path"));
}

TEST_CASE("cli: every output flag respects FIFOs, symlinks and '-'", "[cli][output]") {
  test::TempDir tmp;
  const std::string cloud = test::sample("milk.pcd") + " --set output.timings=false";
  const std::string expected = cli_output("grasp " + cloud);
  // -o - is stdout.
  CHECK(cli_output("grasp " + cloud + " -o -") == expected);
  // -o through a FIFO: the reader gets the same document.
  const std::string fifo = tmp.file("pipe");
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  {
    FifoReader reader(fifo);
    cli_output("grasp " + cloud + " -o " + fifo + " -q");
    CHECK(reader.finish() == expected);
  }
  // Each file output through a symlink: the link stays, its target gets the file.
  for (const std::string flag : {"-o", "--labels-out", "--render", "--annotated-out"}) {
    const std::string link = tmp.file("link" + flag), target = tmp.file("target" + flag);
    test::write_bytes(target, "old");
    REQUIRE(::symlink(target.c_str(), link.c_str()) == 0);
    cli_output("grasp " + cloud + " " + flag + " " + link + " -q");
    INFO(flag);
    CHECK(kind_of(link) == S_IFLNK);
    CHECK(read_bytes(target) != "old");
    CHECK(read_bytes(target).size() > 100);
  }
  // batch: JSON Lines to stdout, --summary and --report through a FIFO and a symlink.
  const std::string records = cli_output("batch " + cloud + " -o - -q");
  CHECK(nlohmann::json::parse(records)["input"]["path"] == test::sample("milk.pcd"));
  const std::string summary_fifo = tmp.file("summary-pipe");
  REQUIRE(::mkfifo(summary_fifo.c_str(), 0600) == 0);
  test::write_bytes(tmp.file("report-target.html"), "old");
  REQUIRE(::symlink(tmp.file("report-target.html").c_str(), tmp.file("report.html").c_str()) == 0);
  {
    FifoReader reader(summary_fifo);
    cli_output("batch " + cloud + " -o " + tmp.file("r.jsonl") + " --summary " + summary_fifo + " --report " +
               tmp.file("report.html") + " -q");
    CHECK(nlohmann::json::parse(reader.finish())["inputs"] == 1);
  }
  CHECK(kind_of(tmp.file("report.html")) == S_IFLNK);
  CHECK(read_bytes(tmp.file("report-target.html")).find("<html") != std::string::npos);
  // As root: a null device of our own stays a device under every output (the
  // bug this guards against replaced /dev/null with a file).
  const std::string null_dev = tmp.file("null");
  if (::mknod(null_dev.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) return;
  cli_output("grasp " + cloud + " -o " + null_dev + " --labels-out " + null_dev + " --render " + null_dev +
             " --annotated-out " + null_dev + " -q");
  cli_output("batch " + cloud + " -o " + null_dev + " --summary " + null_dev + " --report " + null_dev + " -q");
  CHECK(kind_of(null_dev) == S_IFCHR);
}
