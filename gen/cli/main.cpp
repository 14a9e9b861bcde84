// boomtab: mass properties of spinning spacecraft with radial wire booms.
//
// The one error path of the tool: every failure, whatever throws it, ends
// here as one line "boomtab: <command>: <what>" (what names the file and
// line or JSON path, and the rule) and a non-zero exit status; a library's
// bare exception text never reaches the user on its own.  CLI11's parse
// errors keep CLI11's message under the same prefix.  Output that cannot be
// written (a full disk behind standard output) is an error too.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>

#include "boomtab.h"
#include "cli/commands.hpp"
#include "tables/build_table.hpp"
#include "cli/common.hpp"
#include "io/files.hpp"
#include "io/text.hpp"

namespace {

std::string g_command = "";  // the subcommand being run, for messages

std::string prefix() {
  return g_command.empty() ? "boomtab: " : "boomtab: " + g_command + ": ";
}

// `what` under the prefix; a message that already names the command keeps it once.
void report(const std::string& what) {
  std::string w = what;
  if (!g_command.empty() && w.rfind(g_command + ": ", 0) == 0) w = w.substr(g_command.size() + 2);
  // One line whatever the message holds (a file name with a newline, a
  // parser's echo of bytes that are not UTF-8).
  std::fprintf(stderr, "%s%s\n", prefix().c_str(), boomtab::io::escaped(w).c_str());
}

// Exceptions that escape a worker thread would end in std::terminate; say
// what happened in the tool's words instead of "terminate called ...".
[[noreturn]] void on_terminate() {
  std::string what = "internal error: the program stopped on an unexpected condition";
  if (std::exception_ptr p = std::current_exception()) {
    try {
      std::rethrow_exception(p);
    } catch (const std::exception& e) {
      what = std::string("internal error in a worker thread: ") + e.what();
    } catch (...) {
      what = "internal error in a worker thread";
    }
  }
  report(what);
  std::_Exit(70);
}

// Standard output must have been written in full.
int finish(int rc) {
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    report(std::string("standard output: cannot write: ") + std::strerror(errno));
    return rc ? rc : 1;
  }
  return rc;
}

std::string cli11_failure(const CLI::App*, const CLI::Error& e) {
  return prefix() + e.what() + "\nRun with --help for more information.\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::set_terminate(on_terminate);
  // A file-size limit (ulimit -f) makes write() fail with EFBIG, reported
  // with the file's name, instead of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "boomtab: mass properties, tables and break location for spinning "
      "spacecraft with radial wire booms"};
  app.require_subcommand(1);
  // For help2man and bug reports: the tool's version, then the library's.
  app.set_version_flag("--version", std::string(boomtab::kGeneratorVersion) +
                                        "\nC library " BT_VERSION_STRING " (boomtab.h)");
  app.option_defaults()->always_capture_default();  // help shows every default
  app.failure_message(cli11_failure);
  boomtab::cli::add_solve(app);
  boomtab::cli::add_sweep(app);
  boomtab::cli::add_calibrate(app);
  boomtab::cli::add_report(app);
  boomtab::cli::add_bench(app);
  boomtab::cli::add_plots(app);
  boomtab::cli::add_gen(app);
  boomtab::cli::add_inspect(app);
  boomtab::cli::add_eval(app);
  boomtab::cli::add_invert(app);
  boomtab::cli::add_locate(app);
  boomtab::cli::add_locate_plots(app);
  boomtab::cli::add_synth(app);
  boomtab::cli::add_diagnose(app);
  boomtab::cli::add_simulate_attitude(app);
  boomtab::cli::add_attitude(app);
  boomtab::cli::add_bench_attitude(app);
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    // The command's name is known before its callback runs.
    sub->preparse_callback([sub](std::size_t) { g_command = sub->get_name(); });
    // A required option has no default to show, nor has one whose absence
    // is told by its description ("nan": not given; "[]": none).
    for (CLI::Option* o : sub->get_options([](CLI::Option*) { return true; })) {
      if (o->get_required() || o->get_default_str() == "nan" || o->get_default_str() == "[]")
        o->default_str("");
      // An empty value (--spacecraft '') is never taken as "not given".
      if (o->get_type_size_min() > 0) o->check(boomtab::cli::non_empty());
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return finish(app.exit(e));
  } catch (const nlohmann::json::exception& e) {
    // A JSON value of an unexpected type deep in a report: no file to name.
    report(std::string("internal error (JSON): ") + e.what());
    return finish(70);
  } catch (const std::bad_alloc&) {
    report("out of memory");
    return finish(1);
  } catch (const std::logic_error& e) {
    // std::stoi and friends, or a container's at(): a conversion or index
    // that should have been checked before, with no file to name.
    report(std::string("internal error (unchecked value: ") + e.what() + ")");
    return finish(70);
  } catch (const std::system_error& e) {
    report(std::string("system error: ") + e.what());
    return finish(1);
  } catch (const std::exception& e) {
    report(e.what());
    return finish(1);
  } catch (...) {
    report("internal error: unknown exception");
    return finish(70);
  }
  return finish(0);
}
