#pragma once
// Fast fixed-point formatting for output rows: a value rounded to `decimals` places, written as
// an integer with a decimal point, keeping trailing zeros so every column has a fixed number of
// decimals. Several times faster than shortest round-trip to_chars, which matters when
// thousands of bodies are recorded at 60 Hz. Values beyond +-9e12 (never inside an arena) and
// non-finite values fall back to to_chars ("nan", "inf", or exponent form).
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace cmasim {

inline constexpr double kPow10[] = {1.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};

// Writes the decimal digits of `v` ending at `end` (backwards); returns the first digit.
inline char* write_digits_backwards(char* end, std::uint64_t v) {
  static constexpr char kPairs[] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
      "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
      "8081828384858687888990919293949596979899";
  while (v >= 100) {
    const unsigned pair = static_cast<unsigned>(v % 100);
    v /= 100;
    end -= 2;
    std::memcpy(end, kPairs + 2 * pair, 2);
  }
  if (v >= 10) {
    end -= 2;
    std::memcpy(end, kPairs + 2 * v, 2);
  } else {
    *--end = static_cast<char>('0' + v);
  }
  return end;
}

// Writes `v` with `decimals` (0..9) places into `out` (room for 40 bytes); returns the end.
inline char* format_fixed(char* out, double v, int decimals) {
  if (!(std::abs(v) < 9e12)) return std::to_chars(out, out + 40, v).ptr;  // also NaN
  const double scaled = std::abs(v) * kPow10[decimals] + 0.5;
  const auto mag = static_cast<std::uint64_t>(scaled);
  // Digits of the integer part and the fraction, zero-padded to `decimals` places.
  char digits[32];
  char* const end = digits + sizeof digits;
  char* first = write_digits_backwards(end, mag);
  while (end - first < decimals + 1) *--first = '0';
  const int n = static_cast<int>(end - first);
  char* p = out;
  if (v < 0 && mag != 0) *p++ = '-';
  std::memcpy(p, first, n - decimals);
  p += n - decimals;
  if (decimals > 0) {
    *p++ = '.';
    std::memcpy(p, end - decimals, decimals);
    p += decimals;
  }
  return p;
}

// Writes a non-negative or negative integer; returns the end.
inline char* format_int(char* out, long long v) {
  char digits[24];
  char* const end = digits + sizeof digits;
  const std::uint64_t mag =
      v < 0 ? 0ull - static_cast<std::uint64_t>(v) : static_cast<std::uint64_t>(v);
  char* first = write_digits_backwards(end, mag);
  char* p = out;
  if (v < 0) *p++ = '-';
  std::memcpy(p, first, end - first);
  return p + (end - first);
}

}  // namespace cmasim
