// Running gnuplot: every figure of the tool goes through here, so there is
// one way to start it and one way it fails.  No shell is involved
// (posix_spawnp with an argument vector), and no path is ever part of a
// script: gnuplot runs in the plot directory and the script names its data
// and outputs relative to it, by names the tool chose.  A directory name
// with quotes, `$()`, backticks, spaces or newlines is only ever a
// directory name, and the script can be rerun by hand from that directory.
//
// Outputs land atomically: the script writes each output as NAME.part (the
// suffix is gnuplot's ARG1, empty when the script is run by hand), and only
// when gnuplot succeeds is each renamed to NAME; otherwise they are removed.
#pragma once
#include <string>
#include <vector>

namespace boomtab::io {

// The first line of every script: `part`, the suffix of each output name.
extern const char* const kGnuplotPrologue;

// `set output '<name>'.part`, for a name without quotes or control characters.
std::string gnuplot_set_output(const std::string& name);

// `s` as a gnuplot single-quoted string literal (quotes doubled, control
// characters replaced by spaces), for text that is not the tool's own.
std::string gnuplot_quote(const std::string& s);

// Runs `gnuplot -c <script> <suffix>` in directory `dir`, with standard
// input from /dev/null, waits for it, then renames each of `outputs` (names
// relative to `dir`) into place.  Throws std::runtime_error "<what>: gnuplot
// failed on <dir>/<script> (<reason>)" when gnuplot cannot be started, is
// killed, exits non-zero or leaves an output unwritten.
void run_gnuplot(const std::string& what, const std::string& dir, const std::string& script,
                 const std::vector<std::string>& outputs);

}  // namespace boomtab::io
