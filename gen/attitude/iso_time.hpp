// ISO 8601 UTC time tags of boomtab.att/1 (`2026-03-01T12:00:00.250Z`):
// parsed to seconds since 1970-01-01T00:00:00Z (proleptic Gregorian, no
// leap seconds: a tag in a leap second, :60, maps onto the next day's first
// second) and written back with microseconds.
#pragma once
#include <string>

namespace boomtab::att {

// Parses `s`; on failure returns false and sets `why` (the rule broken).
// Accepts a fraction of any length and the zones `Z`, `+hh:mm`, `-hh:mm`,
// `+hhmm`; a tag without a zone is refused (the format is UTC; local time
// would be a guess).
bool parse_iso8601(const std::string& s, double* seconds, std::string* why);

// True if `s` looks like a date-time (starts with dddd-dd-dd).
bool looks_like_iso8601(const std::string& s);

// `2026-03-01T12:00:00.250000Z` for `seconds` since 1970 (rounded to 1 us).
std::string format_iso8601(double seconds);

}  // namespace boomtab::att
