// Reading and writing whole files safely, for every input and output of the
// tool: reads are bounded (regular files only, size checked before a byte
// is read), writes are atomic (a temporary file in the target directory,
// flushed to disk, then renamed over the target), and every failure names
// the file and what went wrong.
//
// Interruption: a temporary file is removed when SIGINT, SIGTERM or SIGHUP
// ends the process, and those signals wait while a set of files is renamed
// into place, so an interrupted run leaves the old set or the new one, never
// a mix and never a stray temporary (SIGKILL and power loss excepted: they
// can leave a hidden ".NAME.boomtab-XXXXXX" file, never a partial target).
#pragma once
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace boomtab::io {

// Thrown for every file problem; what() is "<path>: <what went wrong>".
struct FileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The whole of `path`, which must be a regular file (not a directory, a
// device or a pipe) of at most `max_bytes` bytes.  `what` names the kind of
// file in messages ("table", "spacecraft description").
std::string read_file(const std::string& path, std::uint64_t max_bytes, const std::string& what);
std::vector<unsigned char> read_file_bytes(const std::string& path, std::uint64_t max_bytes,
                                           const std::string& what);

// A set of files written together: add() writes each to a temporary file
// beside its target and flushes it to disk; commit() renames them all into
// place (signals held meanwhile) and flushes the directories.  A set that is
// destroyed uncommitted, or whose add() or commit() fails, leaves no
// temporary file behind and no target changed (a failed add() empties the
// set, so a later commit() writes nothing).  Targets must be distinct and
// their directories must exist.
class AtomicFiles {
 public:
  AtomicFiles() = default;
  ~AtomicFiles();
  AtomicFiles(const AtomicFiles&) = delete;
  AtomicFiles& operator=(const AtomicFiles&) = delete;

  void add(const std::string& path, const void* data, std::size_t n);
  void add(const std::string& path, const std::string& data) {
    add(path, data.data(), data.size());
  }
  void add(const std::string& path, const std::vector<unsigned char>& data) {
    add(path, data.data(), data.size());
  }
  void commit();

 private:
  struct Entry {
    std::string path, tmp;
    int slot;  // in the signal-cleanup registry, -1 if it was full
  };
  void stage(const std::string& path, const void* data, std::size_t n);
  void discard();
  std::vector<Entry> entries_;
};

// Registers a path (a partial output another program writes) to be removed
// if SIGINT, SIGTERM or SIGHUP ends the process while the object lives.
class RemoveOnSignal {
 public:
  explicit RemoveOnSignal(const std::string& path);
  ~RemoveOnSignal();
  RemoveOnSignal(const RemoveOnSignal&) = delete;
  RemoveOnSignal& operator=(const RemoveOnSignal&) = delete;

 private:
  int slot_;
};

// Writes `data` to `path` atomically: readers see the old file or the new
// one, never a part.  The directory must exist.
void write_file_atomic(const std::string& path, const std::string& data);
void write_file_atomic(const std::string& path, const std::vector<unsigned char>& data);

// Creates directory `dir` and any missing parents; returns true if `dir`
// did not exist.  Throws FileError naming the part that exists but is not a
// directory, or that cannot be created.
bool make_directories(const std::string& dir);

// Exclusive advisory lock (flock) on directory `dir` for the object's
// lifetime, so two boomtab runs writing one directory cannot interleave:
// the second prints "<what>: waiting for ..." on stderr and waits.  Where the
// file system has no locks it prints a warning and goes on unlocked.
class DirLock {
 public:
  DirLock(const std::string& dir, const std::string& what);
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
};

// The directory part of `path` ("." for a bare name) and the last component.
std::string dir_name(const std::string& path);
std::string base_name(const std::string& path);

}  // namespace boomtab::io
