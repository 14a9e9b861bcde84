#include "io/text.hpp"

#include <cerrno>
#include <cstdarg>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace boomtab::io {
namespace {

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

// Scans the decimal-number grammar; strtod alone would also take leading
// blanks, hexadecimal, "nan" and "inf".
bool decimal_syntax(const std::string& s) {
  size_t i = 0, n = s.size();
  if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
  size_t digits = 0;
  while (i < n && is_digit(s[i])) ++i, ++digits;
  if (i < n && s[i] == '.') {
    ++i;
    while (i < n && is_digit(s[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    size_t e = 0;
    while (i < n && is_digit(s[i])) ++i, ++e;
    if (e == 0) return false;
  }
  return i == n;
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

// Length of the UTF-8 sequence starting at s[i], 0 if it is malformed.
size_t utf8_length(const std::string& s, size_t i) {
  const auto b = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  size_t len;
  unsigned lo = 0x80, hi = 0xbf;  // allowed range of the second byte
  if (c >= 0xc2 && c <= 0xdf) {
    len = 2;
  } else if (c >= 0xe0 && c <= 0xef) {
    len = 3;
    if (c == 0xe0) lo = 0xa0;  // no overlong forms
    if (c == 0xed) hi = 0x9f;  // no surrogates
  } else if (c >= 0xf0 && c <= 0xf4) {
    len = 4;
    if (c == 0xf0) lo = 0x90;  // no overlong forms
    if (c == 0xf4) hi = 0x8f;  // nothing above U+10FFFF
  } else {
    return 0;
  }
  if (i + len > s.size()) return 0;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (size_t k = 2; k < len; ++k)
    if (b(i + k) < 0x80 || b(i + k) > 0xbf) return 0;
  return len;
}

}  // namespace

std::string parse_double(const std::string& text, double& v) {
  if (text.empty()) return "empty, expected a number";
  if (!decimal_syntax(text)) return "not a number";
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  // ERANGE also flags underflow (a subnormal or zero result), which is a
  // number; only an overflow to infinity is out of range.
  if (end != text.c_str() + text.size()) return "not a number";
  if (!std::isfinite(x)) return "out of range (overflows a double)";
  v = x;
  return "";
}

std::string parse_integer(const std::string& text, long long lo, long long hi, long long& v) {
  if (text.empty()) return "empty, expected an integer";
  size_t i = (text[0] == '+' || text[0] == '-') ? 1 : 0;
  if (i == text.size()) return "not an integer";
  for (size_t k = i; k < text.size(); ++k)
    if (!is_digit(text[k])) return "not an integer";
  errno = 0;
  char* end = nullptr;
  const long long x = std::strtoll(text.c_str(), &end, 10);
  const std::string range =
      "must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi);
  if (errno == ERANGE || x < lo || x > hi) return range;
  v = x;
  return "";
}

std::vector<std::string> split_list(const std::string& text) {
  // Commas separate segments; each segment holds one or more words separated
  // by white space, or none at all, which is an empty item.
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    const std::string seg =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    size_t words = 0;
    std::string word;
    for (size_t i = 0; i <= seg.size(); ++i) {
      if (i == seg.size() || is_space(seg[i])) {
        if (!word.empty()) out.push_back(word), ++words;
        word.clear();
      } else {
        word += seg[i];
      }
    }
    if (words == 0) out.push_back("");
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

bool valid_utf8(const std::string& s, std::size_t* bad_at) {
  for (size_t i = 0; i < s.size();) {
    const size_t n = utf8_length(s, i);
    if (n == 0) {
      if (bad_at) *bad_at = i;
      return false;
    }
    i += n;
  }
  return true;
}

bool has_control_char(const std::string& s, std::size_t* at) {
  for (size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f) {
      if (at) *at = i;
      return true;
    }
  }
  return false;
}

namespace {

std::string escape(const std::string& s, bool quotes) {
  std::string out;
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const size_t n = utf8_length(s, i);
    char buf[8];
    if (quotes && (c == '"' || c == '\\')) {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f || n == 0) {
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out.append(s, i, n);
      i += n;
      continue;
    }
    ++i;
  }
  return out;
}

}  // namespace

std::string escaped(const std::string& s) {
  return escape(s, false);
}

std::string quoted(const std::string& s) {
  return "\"" + escape(s, true) + "\"";
}

std::string fmt(const char* format, ...) {
  char b[1024];
  va_list ap;
  va_start(ap, format);
  std::vsnprintf(b, sizeof b, format, ap);
  va_end(ap);
  return b;
}

}  // namespace boomtab::io
