// Writing an output without harming what its path names. A regular file (or a
// new path) is replaced atomically: written to a new temporary file beside it,
// flushed to disk, renamed over it, keeping its permissions (and, as root, its
// owner). Anything else is written the way a shell's `>` writes to it: a
// symlink is followed to its target, devices, FIFOs and stdout are written in
// place, a Unix socket is connected to. Block devices and directories are
// refused. Renaming over a device node as root is how `-o /dev/null` once
// replaced the device with a file.
#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>

#include "geograsp/errors.hpp"
#include "geograsp/io.hpp"

namespace geograsp {

namespace {

std::string why() { return std::strerror(errno); }

void write_all(int fd, std::string_view text, const std::string& path) {
  while (!text.empty()) {
    const ssize_t n = ::write(fd, text.data(), text.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InputError(path, "write failed: " + (n < 0 ? why() : std::string("nothing written")));
    text.remove_prefix(std::size_t(n));
  }
}

// "-", /dev/stdout, /dev/stderr, /dev/fd/N and /proc/self/fd/N name a
// descriptor this process already has: written through it, never reopened (a
// redirection to a file keeps its meaning: `>>` appends, `>` was truncated).
std::optional<int> descriptor_named(const std::string& path) {
  if (path == "-" || path == "/dev/stdout") return 1;
  if (path == "/dev/stderr") return 2;
  for (std::string_view prefix : {"/dev/fd/", "/proc/self/fd/"}) {
    if (path.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = path.substr(prefix.size());
    if (digits.empty() || digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos)
      return std::nullopt;
    return std::stoi(digits);
  }
  return std::nullopt;
}

std::string parent_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// The path a chain of symlinks ends at (it may not exist yet: a dangling link
// creates its target, as `>` does).
std::string follow_links(std::string path) {
  for (int hop = 0; hop < 40; ++hop) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return path;
    std::string target(4096, '\0');
    const ssize_t n = ::readlink(path.c_str(), target.data(), target.size());
    if (n <= 0 || std::size_t(n) >= target.size()) throw InputError(path, "cannot read the symlink: " + why());
    target.resize(std::size_t(n));
    path = target[0] == '/' ? target : parent_of(path) + "/" + target;
  }
  throw InputError(path, "too many levels of symlinks");
}

// A new file beside `target` (O_EXCL: never an existing file or link), with the
// permissions `old` had or, for a new path, 0666 less the umask as the kernel
// applies it.
int create_temporary(const std::string& target, std::string& name, const struct stat* old) {
  static std::atomic<unsigned> counter{0};
  const std::string dir = parent_of(target);
  const std::string base = target.substr(target.find_last_of('/') + 1);
  for (int attempt = 0; attempt < 100; ++attempt) {
    name = dir + "/." + base + ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) {
      if (old) {
        (void)::fchmod(fd, old->st_mode & 07777);
        if (::geteuid() == 0) (void)::fchown(fd, old->st_uid, old->st_gid);
      }
      return fd;
    }
    if (errno != EEXIST) throw InputError(target, "cannot write: " + why());
  }
  throw InputError(target, "cannot create a temporary file beside it");
}

void replace_atomically(const std::string& target, const std::string& shown, const struct stat* old,
                        std::string_view text) {
  std::string tmp;
  const int fd = create_temporary(target, tmp, old);
  try {
    write_all(fd, text, shown);
    if (::fsync(fd) != 0) throw InputError(shown, "write failed: " + why());
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    const std::string err = why();
    ::unlink(tmp.c_str());
    throw InputError(shown, "write failed: " + err);
  }
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const std::string err = why();
    ::unlink(tmp.c_str());
    throw InputError(shown, "cannot rename the temporary file: " + err);
  }
}

void write_in_place(const std::string& path, std::string_view text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) throw InputError(path, "cannot write: " + why());
  try {
    write_all(fd, text, path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
}

void write_to_socket(const std::string& path, std::string_view text) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (path.size() >= sizeof(address.sun_path)) throw InputError(path, "socket path too long");
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw InputError(path, "cannot create a socket: " + why());
  try {
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0)
      throw InputError(path, "cannot connect to the socket: " + why());
    write_all(fd, text, path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
}

// The kinds of path no output is ever written to.
void refuse_unwritable_kind(const std::string& path, mode_t mode) {
  if (S_ISDIR(mode)) throw InputError(path, "is a directory");
  if (S_ISBLK(mode)) throw InputError(path, "is a block device: geograsp never writes to one");
}

}  // namespace

void write_output(const std::string& path, std::string_view text) {
  if (path.empty()) throw InputError("(output)", "empty output path");
  if (const auto fd = descriptor_named(path)) {
    if (::fcntl(*fd, F_GETFD) < 0) throw InputError(path, "descriptor " + std::to_string(*fd) + " is not open");
    write_all(*fd, text, path);
    return;
  }
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno != ENOENT) throw InputError(path, "cannot write: " + why());
    replace_atomically(path, path, nullptr, text);
    return;
  }
  if (S_ISLNK(st.st_mode)) {
    if (::stat(path.c_str(), &st) != 0) {  // dangling: its target is a new file
      if (errno != ENOENT) throw InputError(path, "cannot write: " + why());
      replace_atomically(follow_links(path), path, nullptr, text);
      return;
    }
    if (S_ISREG(st.st_mode)) {
      replace_atomically(follow_links(path), path, &st, text);
      return;
    }
  }
  if (S_ISREG(st.st_mode)) return replace_atomically(path, path, &st, text);
  refuse_unwritable_kind(path, st.st_mode);
  if (S_ISSOCK(st.st_mode)) return write_to_socket(path, text);
  write_in_place(path, text);  // character devices, FIFOs (waits for a reader, as `>` does)
}

std::FILE* open_output_stream(const std::string& path, bool append) {
  if (path.empty()) throw InputError("(output)", "empty output path");
  if (const auto fd = descriptor_named(path)) {
    const int copy = ::fcntl(*fd, F_DUPFD_CLOEXEC, 3);
    if (copy < 0) throw InputError(path, "descriptor " + std::to_string(*fd) + " is not open");
    std::FILE* f = ::fdopen(copy, append ? "ab" : "wb");
    if (!f) ::close(copy);
    if (!f) throw InputError(path, "cannot write: " + why());
    return f;
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    refuse_unwritable_kind(path, st.st_mode);
    if (S_ISSOCK(st.st_mode)) throw InputError(path, "is a socket: stream JSON Lines to it through a pipe");
  }
  std::FILE* f = std::fopen(path.c_str(), append ? "ab" : "wb");
  if (!f) throw InputError(path, "cannot open for writing: " + why());
  return f;
}

bool is_regular_file(const std::string& path) {
  struct stat st {};
  return !descriptor_named(path) && ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

}  // namespace geograsp
