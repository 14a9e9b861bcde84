#include "io/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace boomtab::io {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw FileError(path + ": " + why);
}

std::string sys_error() {
  return std::strerror(errno);
}

// Opens `path` for reading and checks it is a regular file within the limit.
int open_bounded(const std::string& path, std::uint64_t max_bytes, const std::string& what,
                 std::uint64_t& size) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) fail(path, "cannot open the " + what + ": " + sys_error());
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const std::string e = sys_error();
    ::close(fd);
    fail(path, "cannot stat the " + what + ": " + e);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    fail(path, std::string("not a regular file (") +
                   (S_ISDIR(st.st_mode) ? "a directory" : "a device, pipe or socket") +
                   "), expected a " + what);
  }
  size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes) {
    ::close(fd);
    fail(path, what + " of " + std::to_string(size) + " bytes is larger than the limit of " +
                   std::to_string(max_bytes) + " bytes");
  }
  return fd;
}

template <class Buf>
Buf read_all(const std::string& path, std::uint64_t max_bytes, const std::string& what) {
  std::uint64_t size = 0;
  const int fd = open_bounded(path, max_bytes, what, size);
  Buf out;
  out.resize(static_cast<size_t>(size));
  size_t got = 0;
  while (got < out.size()) {
    const ssize_t n = ::read(fd, &out[got], out.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string e = n < 0 ? sys_error() : "the file shrank while it was read";
      ::close(fd);
      fail(path, "cannot read the " + what + ": " + e);
    }
    got += static_cast<size_t>(n);
  }
  // A file that grew while it was read is read only up to its size at open.
  ::close(fd);
  return out;
}

void write_atomic(const std::string& path, const char* data, size_t n) {
  const size_t slash = path.find_last_of('/');
  const std::string dir =
      slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  std::string tmpl = (slash == std::string::npos ? std::string() : path.substr(0, slash + 1)) +
                     ".boomtab-" + path.substr(slash == std::string::npos ? 0 : slash + 1) +
                     ".XXXXXX";
  const int fd = ::mkstemp(&tmpl[0]);
  if (fd < 0) fail(path, "cannot create a temporary file in " + dir + ": " + sys_error());
  auto abandon = [&](const std::string& why) {
    ::close(fd);
    ::unlink(tmpl.c_str());
    fail(path, why);
  };
  size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd, data + done, n - done);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) abandon("cannot write: " + sys_error());
    done += static_cast<size_t>(w);
  }
  if (::fchmod(fd, 0644) != 0) abandon("cannot set permissions: " + sys_error());
  if (::fsync(fd) != 0) abandon("cannot flush to disk: " + sys_error());
  if (::close(fd) != 0) {
    ::unlink(tmpl.c_str());
    fail(path, "cannot close: " + sys_error());
  }
  if (::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string e = sys_error();
    ::unlink(tmpl.c_str());
    fail(path, "cannot replace the file: " + e);
  }
}

}  // namespace

std::string read_file(const std::string& path, std::uint64_t max_bytes, const std::string& what) {
  return read_all<std::string>(path, max_bytes, what);
}

std::vector<unsigned char> read_file_bytes(const std::string& path, std::uint64_t max_bytes,
                                           const std::string& what) {
  return read_all<std::vector<unsigned char>>(path, max_bytes, what);
}

void write_file_atomic(const std::string& path, const std::string& data) {
  write_atomic(path, data.data(), data.size());
}

void write_file_atomic(const std::string& path, const std::vector<unsigned char>& data) {
  write_atomic(path, reinterpret_cast<const char*>(data.data()), data.size());
}

}  // namespace boomtab::io
