// Reading and writing whole files safely, for every input and output of the
// tool: reads are bounded (regular files only, size checked before a byte
// is read), writes are atomic (a temporary file in the target directory,
// flushed to disk, then renamed over the target), and every failure names
// the file and what went wrong.
#pragma once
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

// Writes `data` to `path` atomically: readers see the old file or the new
// one, never a part.  The directory must exist.
void write_file_atomic(const std::string& path, const std::string& data);
void write_file_atomic(const std::string& path, const std::vector<unsigned char>& data);

}  // namespace boomtab::io
