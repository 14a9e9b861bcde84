#include "cli/data_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "model/spacecraft.hpp"
#include "tables/build_table.hpp"
#include "tables/table_file.hpp"

namespace boomtab::cli {
namespace fs = std::filesystem;

namespace {

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

}  // namespace

std::string data_dir(const std::string& cmd) {
  if (const char* env = std::getenv("BOOMTAB_DATA"); env && *env) {
    if (!is_dir(env))
      throw std::runtime_error(cmd + ": BOOMTAB_DATA=" + env +
                               ": not a directory (it names the directory of the default "
                               "tables; unset it to use the installed ones)");
    return env;
  }
  // The executable's own location (not the current directory), so the
  // installed tool finds its data from anywhere and a relocated PREFIX too.
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::string looked = "BOOMTAB_DATA (not set)";
  if (!ec) {
    const fs::path bin = exe.parent_path();
    for (const fs::path& p : {bin / ".." / "share" / "boomtab", bin / ".." / "tables"}) {
      const fs::path d = p.lexically_normal();
      if (is_dir(d)) return d.string();
      looked += ", " + d.string();
    }
  } else {
    looked += ", the executable's directory (/proc/self/exe: " + ec.message() + ")";
  }
  throw std::runtime_error(cmd + ": no data directory of default tables; looked at " + looked +
                           "; set BOOMTAB_DATA or give the tables by path");
}

std::vector<std::string> default_table_paths(const std::string& cmd) {
  return fuel_table_paths(data_dir(cmd), default_spacecraft().name);
}

std::string default_table_path(const std::string& cmd, double fuel) {
  return data_dir(cmd) + "/" + table_stem(default_spacecraft().name, fuel) + ".btab";
}

}  // namespace boomtab::cli
