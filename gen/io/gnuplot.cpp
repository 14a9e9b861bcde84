#include "io/gnuplot.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace boomtab::io {

void run_gnuplot(const std::string& what, const std::string& script_path) {
  auto fail = [&](const std::string& why) {
    throw std::runtime_error(what + ": gnuplot failed on " + script_path + " (" + why + ")");
  };
  std::string prog = "gnuplot", script = script_path;
  std::vector<char*> argv{prog.data(), script.data(), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", nullptr, nullptr, argv.data(), environ);
  if (rc != 0) fail(std::string("cannot start gnuplot: ") + std::strerror(rc));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) fail(std::string("waitpid: ") + std::strerror(errno));
  if (WIFSIGNALED(status)) fail("killed by signal " + std::to_string(WTERMSIG(status)));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    fail("exit status " + std::to_string(WEXITSTATUS(status)));
}

}  // namespace boomtab::io
