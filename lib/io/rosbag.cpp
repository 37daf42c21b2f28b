// ROS 1 bags, format 2.0 (wiki.ros.org/Bags/Format/2.0): after the line
// "#ROSBAG V2.0\n", records of [uint32 header length][header][uint32 data
// length][data], all little-endian. A header is fields [uint32 length]
// "name=value", its "op" field the record's kind. Messages and their
// connections (topic, type) sit in chunks, uncompressed or compressed whole
// (lz4: the LZ4 frame format; bz2); the index at the end is not read.
#include "geograsp/rosbag.hpp"

#include <bzlib.h>
#include <fcntl.h>
#include <lz4frame.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <cstring>
#include <functional>
#include <string_view>

#include "geograsp/errors.hpp"
#include "geograsp/pointcloud2.hpp"
#include "io/io_detail.hpp"

namespace geograsp {
namespace {

constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
constexpr std::uint32_t kMaxHeaderBytes = 1 << 20;  // record headers and connection data are small
enum Op : std::uint8_t { op_message = 0x02, op_bag_header = 0x03, op_index = 0x04, op_chunk = 0x05,
                         op_chunk_info = 0x06, op_connection = 0x07 };

std::uint32_t le32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}
std::uint64_t le64(const std::uint8_t* p) { return le32(p) | std::uint64_t(le32(p + 4)) << 32; }

// "name=value" fields of a record header (or of a connection's data).
using Fields = std::vector<std::pair<std::string, std::string>>;
bool parse_fields(const std::string& bytes, Fields& out) {
  std::size_t at = 0;
  while (at < bytes.size()) {
    if (bytes.size() - at < 4) return false;
    const std::uint32_t n = le32(reinterpret_cast<const std::uint8_t*>(bytes.data() + at));
    at += 4;
    if (n > bytes.size() - at) return false;
    const std::string field = bytes.substr(at, n);
    at += n;
    const std::size_t eq = field.find('=');
    if (eq == std::string::npos) return false;
    out.emplace_back(field.substr(0, eq), field.substr(eq + 1));
  }
  return true;
}
const std::string* field(const Fields& f, const char* name) {
  for (const auto& [k, v] : f)
    if (k == name) return &v;
  return nullptr;
}

// Reads `n` bytes at `offset` into `out`; false past the end.
using ReadAt = std::function<bool(std::uint64_t offset, std::size_t n, std::uint8_t* out)>;

// A chunk's data decompressed to exactly `raw_size` bytes, or false. The output grows as it is
// produced (1 MiB at a time), never from the claimed size alone: a lie costs nothing.
bool decompress(const std::string& compression, const std::uint8_t* in, std::size_t n, std::uint32_t raw_size,
                std::string& out) {
  constexpr std::size_t kStep = 1 << 20;
  out.clear();
  if (compression == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) return false;
    std::size_t used = 0, result = 1;
    while (result != 0 && out.size() <= raw_size) {  // with no input left, it still flushes what it holds
      const std::size_t at = out.size();
      out.resize(at + kStep);
      std::size_t dst = kStep, src = n - used;
      result = LZ4F_decompress(ctx, out.data() + at, &dst, in + used, &src, nullptr);
      out.resize(at + dst);
      used += src;
      if (LZ4F_isError(result) || (dst == 0 && src == 0)) break;
    }
    LZ4F_freeDecompressionContext(ctx);
    return result == 0 && out.size() == raw_size;
  }
  if (compression == "bz2") {
    bz_stream z{};
    if (BZ2_bzDecompressInit(&z, 0, 0) != BZ_OK) return false;
    z.next_in = const_cast<char*>(reinterpret_cast<const char*>(in));
    z.avail_in = unsigned(n);
    int rc = BZ_OK;
    while (rc == BZ_OK && out.size() <= raw_size) {
      const std::size_t at = out.size();
      out.resize(at + kStep);
      z.next_out = out.data() + at;
      z.avail_out = unsigned(kStep);
      rc = BZ2_bzDecompress(&z);
      out.resize(at + kStep - z.avail_out);
      if (rc == BZ_OK && z.avail_in == 0 && z.avail_out != 0) break;  // the input ended before the stream did
    }
    BZ2_bzDecompressEnd(&z);
    return rc == BZ_STREAM_END && out.size() == raw_size;
  }
  return false;
}

// The bytes [offset, offset + n) of a message: in the file, or in its chunk decompressed.
bool message_bytes(const ReadAt& read, std::uint64_t file_size, const BagMessage& m, std::string& out) {
  if (m.chunk.compression.empty()) {
    if (m.offset > file_size || m.size > file_size - m.offset) return false;
    out.assign(m.size, '\0');
    return read(m.offset, m.size, reinterpret_cast<std::uint8_t*>(out.data()));
  }
  const BagChunk& c = m.chunk;
  if (c.offset > file_size || c.size > file_size - c.offset || c.raw_size > kMaxBagChunkBytes) return false;
  std::string packed(c.size, '\0'), raw;
  if (!read(c.offset, c.size, reinterpret_cast<std::uint8_t*>(packed.data())) ||
      !decompress(c.compression, reinterpret_cast<const std::uint8_t*>(packed.data()), packed.size(), c.raw_size, raw))
    return false;
  if (m.offset > raw.size() || m.size > raw.size() - m.offset) return false;
  out = raw.substr(std::size_t(m.offset), m.size);
  return true;
}

class Scanner {
 public:
  Scanner(ReadAt read, std::uint64_t size, std::string topic, std::uint64_t every)
      : file_(std::move(read)), read_(&file_), size_(size), topic_(std::move(topic)), every_(every ? every : 1) {}

  BagContents run() {
    std::uint8_t magic[kMagic.size()];
    if (size_ < kMagic.size() || !file_(0, kMagic.size(), magic) ||
        std::memcmp(magic, kMagic.data(), kMagic.size()) != 0)
      throw std::invalid_argument("not a ROS 1 bag (no \"#ROSBAG V2.0\" line)");
    try {
      records(kMagic.size(), size_, true);
      if (!indexed_)
        out_.error = "the bag has no index: the recording was cut short (every message before its end is read)";
      else if (chunk_infos_ < chunk_count_)
        out_.error = "the index at the end holds " + std::to_string(chunk_infos_) + " of its " +
                     std::to_string(chunk_count_) + " chunk records: the file was cut short (every message is read)";
    } catch (const std::runtime_error& e) {
      out_.error = e.what();
    }
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail(std::uint64_t at, const std::string& problem) {
    if (!chunk_.compression.empty())  // inside a chunk decompressed: where the chunk is, and where in it
      throw std::runtime_error("byte " + std::to_string(at) + " of the " + chunk_.compression + " chunk at byte " +
                               std::to_string(chunk_.offset) + ": " + problem);
    throw std::runtime_error("byte " + std::to_string(at) + ": " + problem);
  }

  // The records in [begin, end): the file's top level, or one chunk's data.
  void records(std::uint64_t begin, std::uint64_t end, bool top) {
    std::uint64_t at = begin;
    while (at < end) {
      const std::uint64_t start = at;
      const std::uint32_t header_len = u32(at, end, "a record's header length");
      at += 4;
      if (header_len > kMaxHeaderBytes || header_len > end - at)
        fail(start, "a record header of " + std::to_string(header_len) + " bytes runs past " + past(end));
      std::string header(header_len, '\0');
      bytes(at, header_len, header);
      at += header_len;
      Fields f;
      const std::string* op = nullptr;
      if (!parse_fields(header, f) || !(op = field(f, "op")) || op->size() != 1)
        fail(start, "a record header that is not a list of name=value fields with an op");
      const std::uint32_t data_len = u32(at, end, "a record's data length");
      at += 4;
      const std::uint64_t data_at = at;
      const bool cut = data_len > end - at;
      if (cut && !(top && Op(op->front()) == op_chunk))
        fail(start, "a record of " + std::to_string(data_len) + " data bytes runs past " + past(end));
      if (!top && (Op(op->front()) == op_chunk || Op(op->front()) == op_bag_header))
        fail(start, "a chunk or bag header inside a chunk");
      record(Op(op->front()), f, start, data_at, cut ? end - at : data_len, cut);
      at = data_at + data_len;
    }
  }

  void record(Op op, const Fields& f, std::uint64_t start, std::uint64_t data_at, std::uint64_t data_len, bool cut) {
    switch (op) {
      case op_bag_header: {
        const std::string* index_pos = field(f, "index_pos");
        if (!index_pos || index_pos->size() != 8) fail(start, "a bag header without index_pos");
        const std::uint64_t pos = le64(reinterpret_cast<const std::uint8_t*>(index_pos->data()));
        indexed_ = pos != 0 && pos <= size_;
        const std::string* chunks = field(f, "chunk_count");
        chunk_count_ = chunks && chunks->size() == 4 ? le32(reinterpret_cast<const std::uint8_t*>(chunks->data())) : 0;
        break;
      }
      case op_chunk: {
        const std::string* compression = field(f, "compression");
        if (!compression) fail(start, "a chunk without its compression");
        if (*compression == "none") {
          records(data_at, data_at + data_len, false);
          if (cut) fail(data_at + data_len, "the file ends inside a chunk (truncated)");
          break;
        }
        if (*compression != "lz4" && *compression != "bz2")
          fail(start, "a chunk compressed with " + *compression + " (geograsp reads none, lz4 and bz2)");
        if (cut) fail(data_at + data_len, "the file ends inside a " + *compression + " chunk (truncated)");
        const std::string* size = field(f, "size");
        if (!size || size->size() != 4) fail(start, "a chunk without its size");
        BagChunk chunk{*compression, data_at, std::uint32_t(data_len),
                       le32(reinterpret_cast<const std::uint8_t*>(size->data()))};
        if (chunk.raw_size > kMaxBagChunkBytes || data_len > kMaxBagChunkBytes)
          fail(start, "a chunk of " + std::to_string(chunk.raw_size) + " bytes decompressed, more than " +
                          std::to_string(kMaxBagChunkBytes));
        std::string packed(std::size_t(data_len), '\0'), raw;
        bytes(data_at, std::size_t(data_len), packed);
        if (!decompress(chunk.compression, reinterpret_cast<const std::uint8_t*>(packed.data()), packed.size(),
                        chunk.raw_size, raw))
          fail(start, "a " + chunk.compression + " chunk that does not decompress to its " +
                          std::to_string(chunk.raw_size) + " bytes (damaged?)");
        // Its records, read from the decompressed bytes.
        const ReadAt in_chunk = [&raw](std::uint64_t o, std::size_t n, std::uint8_t* out) {
          if (o > raw.size() || n > raw.size() - o) return false;
          std::memcpy(out, raw.data() + o, n);
          return true;
        };
        read_ = &in_chunk;
        chunk_ = chunk;
        try {
          records(0, raw.size(), false);
        } catch (...) {
          read_ = &file_, chunk_ = {};
          throw;
        }
        read_ = &file_, chunk_ = {};
        break;
      }
      case op_connection: {
        const std::string* conn = field(f, "conn");
        const std::string* topic = field(f, "topic");
        if (!conn || conn->size() != 4 || !topic) fail(start, "a connection record without conn or topic");
        if (data_len > kMaxHeaderBytes) fail(start, "a connection header of " + std::to_string(data_len) + " bytes");
        std::string data(std::size_t(data_len), '\0');
        bytes(data_at, std::size_t(data_len), data);
        Fields c;
        const std::string* type = nullptr;
        if (!parse_fields(data, c) || !(type = field(c, "type"))) fail(start, "a connection without its type");
        const std::uint32_t id = le32(reinterpret_cast<const std::uint8_t*>(conn->data()));
        connections_[id] = *topic;
        out_.topics[*topic] = *type;
        break;
      }
      case op_message: {
        const std::string* conn = field(f, "conn");
        const std::string* time = field(f, "time");
        if (!conn || conn->size() != 4 || !time || time->size() != 8) fail(start, "a message without conn or time");
        const auto c = connections_.find(le32(reinterpret_cast<const std::uint8_t*>(conn->data())));
        if (c == connections_.end()) fail(start, "a message on a connection the bag has not declared");
        const std::uint64_t index = counts_[c->second]++;
        if (c->second != topic_ || index % every_ != 0) break;
        BagMessage m;
        m.topic = c->second;
        m.stamp_sec = le32(reinterpret_cast<const std::uint8_t*>(time->data()));
        m.stamp_nsec = le32(reinterpret_cast<const std::uint8_t*>(time->data() + 4));
        m.index = index;
        m.offset = data_at;
        m.size = std::uint32_t(data_len);
        m.chunk = chunk_;
        out_.messages.push_back(std::move(m));
        break;
      }
      case op_chunk_info:
        ++chunk_infos_;
        break;
      case op_index:
        break;
      default:
        fail(start, "a record of unknown op " + std::to_string(int(op)));
    }
  }

  std::string past(std::uint64_t end) const {
    return end == size_ && chunk_.compression.empty() ? "the end of the file (truncated)" : "the end of its chunk";
  }
  std::uint32_t u32(std::uint64_t at, std::uint64_t end, const char* what) {
    std::uint8_t b[4];
    if (end - at < 4 || !(*read_)(at, 4, b)) fail(at, std::string("the file ends inside ") + what + " (truncated)");
    return le32(b);
  }
  void bytes(std::uint64_t at, std::size_t n, std::string& out) {
    if (!(*read_)(at, n, reinterpret_cast<std::uint8_t*>(out.data()))) fail(at, "cannot read (truncated?)");
  }

  ReadAt file_;
  const ReadAt* read_;  // the file, or the chunk being read decompressed
  BagChunk chunk_;      // that chunk (none: the file)
  std::uint64_t size_;
  std::string topic_;
  std::uint64_t every_;
  bool indexed_ = false;
  std::uint32_t chunk_count_ = 0, chunk_infos_ = 0;  // the bag header's count, and the index's records seen
  std::map<std::uint32_t, std::string> connections_;
  std::map<std::string, std::uint64_t> counts_;
  BagContents out_;
};

class File {
 public:
  explicit File(const std::string& path) : path_(path), fd_(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {
    if (fd_ < 0) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd_);
      throw InputError(path, "a bag must be a regular file (it is read by offset)");
    }
    size_ = std::uint64_t(st.st_size);
  }
  ~File() { ::close(fd_); }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  bool read(std::uint64_t offset, std::size_t n, std::uint8_t* out) const {
    std::size_t got = 0;
    while (got < n) {
      const ssize_t k = ::pread(fd_, out + got, n - got, off_t(offset + got));
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) return false;
      got += std::size_t(k);
    }
    return true;
  }
  std::uint64_t size() const { return size_; }

 private:
  std::string path_;
  int fd_;
  std::uint64_t size_ = 0;
};

}  // namespace

namespace detail {
BagContents scan_bag_bytes(std::string_view bytes, const std::string& topic, std::uint64_t every) {
  const ReadAt read = [&](std::uint64_t offset, std::size_t n, std::uint8_t* out) {
    if (offset > bytes.size() || n > bytes.size() - offset) return false;
    std::memcpy(out, bytes.data() + offset, n);
    return true;
  };
  return Scanner(read, bytes.size(), topic, every).run();
}
bool bag_message_bytes(std::string_view bytes, const BagMessage& m, std::string& out) {
  const ReadAt read = [&](std::uint64_t offset, std::size_t n, std::uint8_t* o) {
    if (offset > bytes.size() || n > bytes.size() - offset) return false;
    std::memcpy(o, bytes.data() + offset, n);
    return true;
  };
  return message_bytes(read, bytes.size(), m, out);
}
}  // namespace detail

bool is_bag_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return false;
  char head[kMagic.size()];
  struct stat st {};
  const bool ok = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) &&
                  ::pread(fd, head, sizeof head, 0) == ssize_t(sizeof head) &&
                  std::memcmp(head, kMagic.data(), kMagic.size()) == 0;
  ::close(fd);
  return ok;
}

BagContents scan_bag(const std::string& path, const std::string& topic, std::uint64_t every) {
  const File file(path);
  try {
    return Scanner([&](std::uint64_t o, std::size_t n, std::uint8_t* out) { return file.read(o, n, out); },
                   file.size(), topic, every)
        .run();
  } catch (const std::invalid_argument& e) {
    throw InputError(path, e.what());
  }
}

std::string read_bag_message(const std::string& path, const BagMessage& m, const ReadLimits& limits) {
  const std::uint64_t max_bytes = std::uint64_t(std::max<std::int64_t>(std::int64_t(1) << 28, limits.max_points * 256));
  if (m.size > max_bytes)
    throw InputError(path, "message " + std::to_string(m.index) + " on " + m.topic + " has " + std::to_string(m.size) +
                               " bytes, more than a cloud within input.max_points may hold");
  const File file(path);
  std::string bytes;
  if (!message_bytes([&](std::uint64_t o, std::size_t n, std::uint8_t* out) { return file.read(o, n, out); },
                     file.size(), m, bytes))
    throw InputError(path, "cannot read message " + std::to_string(m.index) + " on " + m.topic +
                               (m.chunk.compression.empty() ? "" : " from its " + m.chunk.compression + " chunk") +
                               " (the file changed since it was scanned?)");
  return bytes;
}

BagCloud read_bag_cloud(const std::string& path, const BagMessage& m, const ReadLimits& limits) {
  const std::string where = "message " + std::to_string(m.index) + " on " + m.topic;
  const std::string bytes = read_bag_message(path, m, limits);
  try {
    const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
    const PointCloud2Message message = decode_pointcloud2(data, bytes.size(), where);
    BagCloud out;
    out.loaded = loaded_cloud(read_points(message, where, limits), message, path, "rosbag/PointCloud2");
    out.frame_id = message.frame_id;
    out.stamp_sec = message.stamp_sec, out.stamp_nsec = message.stamp_nsec;
    return out;
  } catch (const InputError& e) {
    throw InputError(path, e.what());
  }
}

}  // namespace geograsp
