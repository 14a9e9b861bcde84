#include "io/files.hpp"

#include "io/text.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <set>

namespace boomtab::io {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw FileError(path + ": " + why);
}

std::string sys_error(int e = errno) {
  return std::strerror(e);
}

// ---------------------------------------------------------------- signals
// Temporary files in flight, so that SIGINT, SIGTERM and SIGHUP remove them
// before the process ends (the handler may only use async-signal-safe
// calls: it reads fixed slots and calls unlink).  Slot states: 0 free,
// 1 being filled, 2 live.
constexpr int kSlots = 64;
constexpr size_t kSlotPath = 4096;
struct Slot {
  std::atomic<int> state{0};
  char path[kSlotPath];
};
Slot g_slots[kSlots];
const int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void remove_temporaries_and_die(int sig) {
  for (Slot& s : g_slots)
    if (s.state.load() == 2) ::unlink(s.path);
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  ::raise(sig);  // delivered with the default action when the handler returns
}

// Installs the handler for each signal that still has its default action
// (an ignored SIGHUP under nohup stays ignored; another handler is kept).
void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : kCleanupSignals) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL) continue;
      struct sigaction sa {};
      sa.sa_handler = remove_temporaries_and_die;
      sigemptyset(&sa.sa_mask);
      for (int s : kCleanupSignals) sigaddset(&sa.sa_mask, s);
      ::sigaction(sig, &sa, nullptr);
    }
  });
}

int register_temporary(const std::string& path) {
  install_handlers();
  if (path.size() >= kSlotPath) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_slots[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      g_slots[i].state.store(2);
      return i;
    }
  }
  return -1;  // full: the file is still removed on every error path, not on a signal
}

void unregister_temporary(int slot) {
  if (slot >= 0) g_slots[slot].state.store(0);
}

// Holds SIGINT, SIGTERM and SIGHUP in this thread for its lifetime; a signal
// that arrives meanwhile is delivered when it ends.
class SignalHold {
 public:
  SignalHold() {
    sigset_t s;
    sigemptyset(&s);
    for (int sig : kCleanupSignals) sigaddset(&s, sig);
    ::pthread_sigmask(SIG_BLOCK, &s, &old_);
  }
  ~SignalHold() { ::pthread_sigmask(SIG_SETMASK, &old_, nullptr); }

 private:
  sigset_t old_;
};

// ---------------------------------------------------------------- reading
// "a table", "an attitude telemetry": the kind of file, for messages.
std::string with_article(const std::string& what) {
  if (what.empty()) return "a file";
  return (std::string("aeiou").find(what.front()) == std::string::npos ? "a " : "an ") + what;
}

// Opens `path` for reading and checks it is a regular file within the limit.
// O_NONBLOCK: opening a FIFO must not wait for a writer (it is refused next).
int open_bounded(const std::string& path, std::uint64_t max_bytes, const std::string& what,
                 std::uint64_t& size) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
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
                   "), expected " + with_article(what));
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

void fsync_directory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // the renames are done; durability is best effort here
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

std::string read_file(const std::string& path, std::uint64_t max_bytes, const std::string& what) {
  return read_all<std::string>(path, max_bytes, what);
}

std::vector<unsigned char> read_file_bytes(const std::string& path, std::uint64_t max_bytes,
                                           const std::string& what) {
  return read_all<std::vector<unsigned char>>(path, max_bytes, what);
}

// ---------------------------------------------------------------- paths
std::string dir_name(const std::string& path) {
  std::string p = path;
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  const size_t slash = p.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return p.substr(0, slash);
}

std::string base_name(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool make_directories(const std::string& dir) {
  if (dir.empty()) fail(dir, "empty directory name");
  struct stat st {};
  if (::stat(dir.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return false;
    fail(dir, "exists and is not a directory");
  }
  if (errno != ENOENT && errno != ENOTDIR) fail(dir, "cannot use the directory: " + sys_error());
  const std::string parent = dir_name(dir);
  if (parent != dir) make_directories(parent);  // throws for a part that is a file
  if (::mkdir(dir.c_str(), 0777) != 0 && errno != EEXIST)
    fail(dir, "cannot create the directory: " + sys_error());
  return true;
}

// ---------------------------------------------------------------- writing
AtomicFiles::~AtomicFiles() {
  discard();
}

void AtomicFiles::discard() {
  for (const Entry& e : entries_) {
    ::unlink(e.tmp.c_str());
    unregister_temporary(e.slot);
  }
  entries_.clear();
}

void AtomicFiles::add(const std::string& path, const void* data, std::size_t n) {
  try {
    stage(path, data, n);
  } catch (...) {
    discard();  // a set with a failed member is not committed in part
    throw;
  }
}

void AtomicFiles::stage(const std::string& path, const void* data, std::size_t n) {
  const std::string base = base_name(path);
  if (base.empty() || base == "." || base == "..") fail(path, "not a file name");
  for (const Entry& e : entries_)
    if (e.path == path) fail(path, "written twice in one set of output files");
  struct stat st {};
  mode_t mode = 0644;
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) fail(path, "cannot write: it is a directory");
    if (S_ISREG(st.st_mode)) mode = st.st_mode & 07777;  // a replaced file keeps its mode
  }
  const std::string dir = dir_name(path);
  std::string tmp = (path.size() > base.size() ? path.substr(0, path.size() - base.size()) : "") +
                    "." + base.substr(0, 100) + ".boomtab-XXXXXX";
  int fd;
  {
    SignalHold hold;  // so that no signal falls between mkstemp and the registry
    fd = ::mkstemp(&tmp[0]);
    if (fd >= 0) entries_.push_back({path, tmp, register_temporary(tmp)});
  }
  if (fd < 0) {
    const int e = errno;
    discard();
    fail(path, "cannot create a temporary file in " + dir + ": " + sys_error(e));
  }
  auto abandon = [&](const std::string& why) {
    ::close(fd);
    discard();
    fail(path, why);
  };
  const char* p = static_cast<const char*>(data);
  size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd, p + done, n - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) abandon("cannot write: " + (w < 0 ? sys_error() : std::string("no progress")));
    done += static_cast<size_t>(w);
  }
  if (::fchmod(fd, mode) != 0) abandon("cannot set permissions: " + sys_error());
  if (::fsync(fd) != 0) abandon("cannot flush to disk: " + sys_error());
  if (::close(fd) != 0) {
    const int e = errno;
    discard();
    fail(path, "cannot write (close failed): " + sys_error(e));
  }
}

void AtomicFiles::commit() {
  SignalHold hold;
  // Every target is checked before the first rename, so that a failure
  // leaves no target replaced.
  for (const Entry& e : entries_) {
    struct stat st {};
    if (::stat(e.path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
      discard();
      fail(e.path, "cannot write: it is a directory");
    }
  }
  std::set<std::string> dirs;
  for (size_t i = 0; i < entries_.size(); ++i) {
    const Entry& e = entries_[i];
    if (::rename(e.tmp.c_str(), e.path.c_str()) != 0) {
      const std::string why = sys_error();
      std::string done;
      for (size_t k = 0; k < i; ++k) done += (k ? ", " : "") + entries_[k].path;
      entries_.erase(entries_.begin(), entries_.begin() + static_cast<long>(i));
      discard();
      fail(e.path, "cannot replace the file: " + why +
                       (done.empty() ? "" : " (already written: " + done + ")"));
    }
    unregister_temporary(e.slot);
    dirs.insert(dir_name(e.path));
  }
  entries_.clear();
  for (const std::string& d : dirs) fsync_directory(d);
}

void write_file_atomic(const std::string& path, const std::string& data) {
  AtomicFiles f;
  f.add(path, data);
  f.commit();
}

void write_file_atomic(const std::string& path, const std::vector<unsigned char>& data) {
  AtomicFiles f;
  f.add(path, data);
  f.commit();
}

RemoveOnSignal::RemoveOnSignal(const std::string& path) {
  SignalHold hold;
  slot_ = register_temporary(path);
}

RemoveOnSignal::~RemoveOnSignal() {
  unregister_temporary(slot_);
}

// ---------------------------------------------------------------- locks
DirLock::DirLock(const std::string& dir, const std::string& what) {
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) fail(dir, "cannot open the directory to lock it: " + sys_error());
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  if (errno == EWOULDBLOCK) {
    std::fprintf(stderr, "%s: waiting for another boomtab run that is writing into %s\n",
                 what.c_str(), escaped(dir).c_str());
    int rc;
    while ((rc = ::flock(fd_, LOCK_EX)) != 0 && errno == EINTR) {
    }
    if (rc == 0) return;
  }
  // No locks on this file system (some network file systems): say so.
  std::fprintf(stderr, "%s: warning: cannot lock %s (%s); concurrent runs are not excluded\n",
               what.c_str(), escaped(dir).c_str(), sys_error().c_str());
}

DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

}  // namespace boomtab::io
