// Strict text conversions shared by every reader of the tool (command-line
// options, CSV fields, table headers): the whole text must be the value, so
// "0.3x", "", "nan", "inf", "0x1p3" and " 1" are refused with the reason,
// while a subnormal such as 1e-310 is a number like any other.  Also the
// UTF-8 check that text fields of the formats need.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace boomtab::io {

// Parses a decimal number ([+-]digits[.digits][(e|E)[+-]digits], or
// .digits).  Returns "" and sets `v`, or returns why the text is not a
// finite number ("empty", "not a number", "out of range (overflows a
// double)").  A value below the smallest subnormal rounds to 0.
std::string parse_double(const std::string& text, double& v);

// Parses a decimal integer ([+-]digits) within [lo, hi]; returns "" or why not.
std::string parse_integer(const std::string& text, long long lo, long long hi, long long& v);

// printf into a std::string (at most 1023 bytes; longer output is cut).
std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));

// Splits a list given as "a,b,c", "a b c" or "a, b, c": commas separate,
// white space around an item is dropped, white space alone also separates.
// An empty item (",a", "a,,b", "a,") is kept as "" so the caller refuses it.
std::vector<std::string> split_list(const std::string& text);

// True if `s` is well-formed UTF-8 (no overlong forms, no surrogates, at
// most U+10FFFF).  `bad_at` receives the offset of the first bad byte.
bool valid_utf8(const std::string& s, std::size_t* bad_at = nullptr);

// True if `s` holds an ASCII control character (0x00-0x1f, 0x7f); such
// bytes in a name would move a terminal's cursor or split a log line.
bool has_control_char(const std::string& s, std::size_t* at = nullptr);

// `s` for a message on one line: control characters and bytes that are
// not UTF-8 written as escapes (\n, \t, \x1b), the rest as it is.
std::string escaped(const std::string& s);

// `s` for a message: in double quotes, escaped as above, and with quotes
// and backslashes escaped too.
std::string quoted(const std::string& s);

}  // namespace boomtab::io
