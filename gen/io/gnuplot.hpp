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

// Runs `gnuplot <script_name>` with `dir` as its working directory: the
// script names its data and output files relative to `dir`, so the
// directory's name -- whatever it holds -- never appears inside the script.
void run_gnuplot_in(const std::string& what, const std::string& dir,
                    const std::string& script_name);

// `text` as a gnuplot single-quoted string literal (quotes doubled, line
// breaks as spaces), for titles built from user data (spacecraft names).
std::string gnuplot_quote(const std::string& text);

}  // namespace boomtab::io
