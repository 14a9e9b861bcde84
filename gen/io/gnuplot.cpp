#include "io/gnuplot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "io/files.hpp"

extern char** environ;

namespace boomtab::io {

const char* const kGnuplotPrologue = "part = exists(\"ARGC\") && ARGC > 0 ? ARG1 : ''\n";

std::string gnuplot_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '\'')
      out += "''";  // the only escape inside gnuplot's single quotes
    else if (u < 0x20 || u == 0x7f)
      out += ' ';  // a newline would end the command
    else
      out += c;
  }
  return out + "'";
}

std::string gnuplot_set_output(const std::string& name) {
  return "set output " + gnuplot_quote(name) + ".part\n";
}

namespace {

// Removes the partial outputs of a run that failed.
void remove_parts(const std::string& dir, const std::vector<std::string>& outputs,
                  const std::string& suffix) {
  for (const std::string& o : outputs) ::unlink((dir + "/" + o + suffix).c_str());
}

// Flushes a finished output to disk before it is renamed into place; false
// if it cannot be flushed or, for a PNG, lacks its final IEND chunk (gnuplot
// can exit 0 after a failed write, on a full disk for one).
bool finish_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  bool ok = ::fsync(fd) == 0;
  const size_t n = path.size();
  if (ok && n > 9 && path.find(".png.part-") != std::string::npos) {
    static const unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
    unsigned char tail[12] = {0};
    const off_t end = ::lseek(fd, 0, SEEK_END);
    ok = end >= 12 && ::pread(fd, tail, 12, end - 12) == 12 && std::memcmp(tail, iend, 12) == 0;
  }
  ::close(fd);
  return ok;
}

}  // namespace

void run_gnuplot(const std::string& what, const std::string& dir, const std::string& script,
                 const std::vector<std::string>& outputs) {
  static std::atomic<int> runs{0};
  const std::string suffix =
      ".part-" + std::to_string(::getpid()) + "-" + std::to_string(runs.fetch_add(1));
  auto fail = [&](const std::string& why) {
    remove_parts(dir, outputs, suffix);
    throw std::runtime_error(what + ": gnuplot failed on " + dir + "/" + script + " (" + why + ")");
  };
  std::vector<std::unique_ptr<RemoveOnSignal>> guard;  // an interrupted run leaves no parts
  for (const std::string& o : outputs)
    guard.push_back(std::make_unique<RemoveOnSignal>(dir + "/" + o + suffix));
  std::string prog = "gnuplot", c = "-c", s = script, a = suffix;
  std::vector<char*> argv{prog.data(), c.data(), s.data(), a.data(), nullptr};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addchdir_np(&fa, dir.c_str());
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) fail(std::string("cannot start gnuplot: ") + std::strerror(rc));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) fail(std::string("waitpid: ") + std::strerror(errno));
  if (WIFSIGNALED(status)) fail("killed by signal " + std::to_string(WTERMSIG(status)));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    fail("exit status " + std::to_string(WEXITSTATUS(status)));
  for (const std::string& o : outputs)
    if (::access((dir + "/" + o + suffix).c_str(), F_OK) != 0) fail("it did not write " + o);
  for (const std::string& o : outputs)
    if (!finish_file(dir + "/" + o + suffix))
      fail("it wrote " + o + " only in part (is the disk full?)");
  for (const std::string& o : outputs) {
    const std::string part = dir + "/" + o + suffix, final_name = dir + "/" + o;
    if (::rename(part.c_str(), final_name.c_str()) != 0)
      fail("cannot rename " + part + " to " + final_name + ": " + std::strerror(errno));
  }
}

}  // namespace boomtab::io
