#include "io/gnuplot.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace boomtab::io {

namespace {

// `dir` empty: the caller's working directory.
void spawn_gnuplot(const std::string& what, const std::string& dir,
                   const std::string& script_path) {
  const std::string shown = dir.empty() ? script_path : dir + "/" + script_path;
  auto fail = [&](const std::string& why) {
    throw std::runtime_error(what + ": gnuplot failed on " + shown + " (" + why + ")");
  };
  std::string prog = "gnuplot", script = script_path;
  std::vector<char*> argv{prog.data(), script.data(), nullptr};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (!dir.empty() && posix_spawn_file_actions_addchdir_np(&fa, dir.c_str()) != 0) {
    posix_spawn_file_actions_destroy(&fa);
    fail("cannot set its working directory");
  }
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
}

}  // namespace

void run_gnuplot(const std::string& what, const std::string& script_path) {
  spawn_gnuplot(what, "", script_path);
}

void run_gnuplot_in(const std::string& what, const std::string& dir,
                    const std::string& script_name) {
  spawn_gnuplot(what, dir, script_name);
}

std::string gnuplot_quote(const std::string& text) {
  std::string q = "'";
  for (char c : text) {
    if (c == '\'')
      q += "''";
    else if (c == '\n' || c == '\r')
      q += ' ';
    else
      q += c;
  }
  return q + "'";
}

}  // namespace boomtab::io
