// Running gnuplot on a script file: every figure of the tool goes through
// here, so there is one way to start it and one way it fails.  No shell is
// involved (posix_spawnp with an argument vector), so a directory or file
// name with quotes, `$()`, spaces or newlines is only ever a file name.
#pragma once
#include <string>

namespace boomtab::io {

// Runs `gnuplot <script_path>` and waits for it.  Throws std::runtime_error
// "<what>: gnuplot failed on <script_path> (<reason>)" when gnuplot cannot
// be started, is killed, or exits non-zero.
void run_gnuplot(const std::string& what, const std::string& script_path);

}  // namespace boomtab::io
