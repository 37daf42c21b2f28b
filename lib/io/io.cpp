#include <lzf.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

#include "io/io_detail.hpp"

namespace geograsp {

namespace {

LoadedCloud parse_view(std::string_view bytes, const std::string& name, const ReadLimits& limits) {
  if (bytes.empty()) throw InputError(name, "empty file");
  if (bytes.compare(0, 4, "ply\n") == 0 || bytes.compare(0, 5, "ply\r\n") == 0)
    return detail::parse_ply(bytes, name, limits);
  return detail::parse_pcd(bytes, name, limits);
}

// The file read into memory with pread(). Not mapped: another process truncating
// the file while it is parsed would make a mapping's pages vanish (SIGBUS); a
// copy stays whole, and a file shorter than its size at open is an error.
class FileBytes {
 public:
  FileBytes(const std::string& path, std::size_t size) : data_(new char[size]), size_(size) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
    std::size_t got = 0;
    while (got < size) {
      const ssize_t n = ::pread(fd, data_.get() + got, size - got, off_t(got));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const int err = errno;
        ::close(fd);
        if (n == 0)
          throw InputError(path, "file shrank from " + std::to_string(size) + " to " + std::to_string(got) +
                                     " bytes while it was read (is another process writing it?)");
        throw InputError(path, std::string("cannot read: ") + std::strerror(err));
      }
      got += std::size_t(n);
    }
    ::close(fd);
  }
  std::string_view view() const { return {data_.get(), size_}; }

 private:
  std::unique_ptr<char[]> data_;
  std::size_t size_ = 0;
};

}  // namespace

LoadedCloud parse_cloud(const std::string& bytes, const std::string& name, const ReadLimits& limits) {
  return parse_view(bytes, name, limits);
}

namespace {
// A cloud at the point limit with generous fields stays well below this.
std::int64_t max_file_bytes(const ReadLimits& limits) {
  return std::max<std::int64_t>(std::int64_t(1) << 28, limits.max_points * 256);
}
}  // namespace

LoadedCloud read_cloud_from(int fd, const std::string& name, const ReadLimits& limits) {
  const std::int64_t max_bytes = max_file_bytes(limits);
  std::string bytes;
  char chunk[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(name, std::string("cannot read: ") + std::strerror(errno));
    if (n == 0) break;
    if (std::int64_t(bytes.size()) + n > max_bytes)
      throw InputError(name, "more than " + std::to_string(max_bytes) + " bytes, larger than any cloud of " +
                                 std::to_string(limits.max_points) + " points (input.max_points)");
    bytes.append(chunk, std::size_t(n));
  }
  return parse_view(bytes, name, limits);
}

LoadedCloud read_cloud(const std::string& path, const ReadLimits& limits) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path, std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw InputError(path, "is a directory, not a cloud file");
  if (!S_ISREG(st.st_mode)) throw InputError(path, "is not a regular file");
  if (st.st_size == 0) throw InputError(path, "empty file");
  const std::int64_t max_bytes = max_file_bytes(limits);
  if (std::int64_t(st.st_size) > max_bytes)
    throw InputError(path, "file of " + std::to_string(st.st_size) + " bytes is larger than any cloud of " +
                               std::to_string(limits.max_points) + " points (input.max_points)");
  const FileBytes file(path, std::size_t(st.st_size));
  return parse_view(file.view(), path, limits);
}

void write_labelled_pcd(const std::string& path, const Cloud& cloud, const std::vector<std::uint32_t>& labels) {
  if (labels.size() != cloud.size()) throw Error("write_labelled_pcd: one label per point is required");
  const std::size_t n = cloud.size();
  const bool colour = cloud.rgba.size() == n && n > 0;
  std::ostringstream header;
  header << "# .PCD v0.7 - Point Cloud Data file format (geograsp labels: 0 none, 1 table, 2+k object k)\n"
         << "VERSION 0.7\n"
         << (colour ? "FIELDS x y z rgba label\nSIZE 4 4 4 4 4\nTYPE F F F U U\nCOUNT 1 1 1 1 1\n"
                    : "FIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n")
         << "WIDTH " << (cloud.organized() ? cloud.width : n) << "\nHEIGHT " << (cloud.organized() ? cloud.height : 1)
         << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA binary_compressed\n";
  // Columns: x..., y..., z..., [rgba...], label...
  std::string raw;
  raw.reserve(n * (colour ? 20 : 16));
  auto put = [&](const void* p) { raw.append(static_cast<const char*>(p), 4); };
  for (int a = 0; a < 3; ++a)
    for (const Vec3& p : cloud.points) put(&p[a]);
  if (colour)
    for (std::uint32_t c : cloud.rgba) put(&c);
  for (std::uint32_t l : labels) put(&l);
  std::string packed(raw.size() + raw.size() / 2 + 64, '\0');
  unsigned int size =
      raw.empty() ? 0 : lzf_compress(raw.data(), unsigned(raw.size()), packed.data(), unsigned(packed.size()));
  if (size == 0 && !raw.empty()) throw Error("write_labelled_pcd: compression failed");
  const std::uint32_t sizes[2] = {std::uint32_t(size), std::uint32_t(raw.size())};
  std::string text = header.str();
  text.append(reinterpret_cast<const char*>(sizes), 8);
  text.append(packed.data(), size);
  write_output(path, text);
}

}  // namespace geograsp
