#pragma once
//! Internal: the scanning primitives of the text readers (OBJ, OFF, ascii PLY/STL, VRML).
//! Pointers into [begin, end); nothing allocates, nothing depends on the C locale.
#include <charconv>
#include <cstdint>
#include <limits>
#include <string_view>
#include <system_error>

namespace mm::detail {

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
inline bool is_space(char c) { return is_blank(c) || c == '\n'; }

//! `s` without leading and trailing spaces (is_space).
inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

inline const char* skip_blanks(const char* p, const char* end) {
  while (p != end && is_blank(*p)) ++p;
  return p;
}
inline const char* skip_spaces(const char* p, const char* end) {
  while (p != end && is_space(*p)) ++p;
  return p;
}
//! Past the next '\n' (or end).
inline const char* skip_line(const char* p, const char* end) {
  while (p != end && *p != '\n') ++p;
  return p == end ? p : p + 1;
}
//! The run of non-space characters at p.
inline std::string_view token_at(const char* p, const char* end) {
  const char* q = p;
  while (q != end && !is_space(*q)) ++q;
  return {p, static_cast<std::size_t>(q - p)};
}

//! Parses a decimal floating-point number at p ("+1.5e3", "-2.", "nan", "inf"); returns the
//! first character after it, or nullptr when none starts at p. Out-of-range values become ±inf
//! or ±0, as strtod would give them.
inline const char* parse_double(const char* p, const char* end, double& out) {
  const char* start = p;
  if (p != end && *p == '+') {
    ++p;
    if (p != end && (*p == '-' || *p == '+')) return nullptr;
  }
  auto [q, ec] = std::from_chars(p, end, out, std::chars_format::general);
  if (ec == std::errc()) return q;
  if (ec != std::errc::result_out_of_range) return nullptr;
  long double wide = 0;
  auto [q2, ec2] = std::from_chars(p, end, wide, std::chars_format::general);
  if (ec2 == std::errc()) {
    out = static_cast<double>(wide);
    return q2;
  }
  // Still out of range: overflow when the exponent is positive, underflow otherwise.
  bool negative_exponent = false;
  for (const char* c = p; c != q; ++c) {
    if ((*c == 'e' || *c == 'E') && c + 1 != q) negative_exponent = c[1] == '-';
  }
  const bool negative = *p == '-' || (start != p && *start == '-');
  const double magnitude = negative_exponent ? 0.0 : std::numeric_limits<double>::infinity();
  out = negative ? -magnitude : magnitude;
  return q;
}

//! Parses a decimal integer (optional sign) of at most 18 digits; returns the first character
//! after it, or nullptr.
inline const char* parse_int64(const char* p, const char* end, std::int64_t& out) {
  bool negative = false;
  if (p != end && (*p == '-' || *p == '+')) {
    negative = *p == '-';
    ++p;
  }
  const char* digits = p;
  std::uint64_t value = 0;  // wraps harmlessly past 19 digits: those are rejected below
  while (p != end) {
    const unsigned d = static_cast<unsigned>(*p - '0');
    if (d > 9) break;
    value = value * 10 + d;
    ++p;
  }
  if (p == digits || p - digits > 18) return nullptr;  // more digits than any index or count needs
  out = negative ? -static_cast<std::int64_t>(value) : static_cast<std::int64_t>(value);
  return p;
}

}  // namespace mm::detail
