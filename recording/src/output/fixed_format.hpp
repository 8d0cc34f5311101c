#pragma once
// Fixed-point formatting for output rows: a value rounded to `decimals` places, trailing zeros
// kept so every column has a fixed number of decimals. The rounding is correct: the exact binary
// value of v times 10^decimals is rounded to the nearest integer, halfway cases to even, which
// is what printf("%.*f") and std::to_chars(..., fixed, decimals) write. (Scaling and adding 0.5
// in floating point, as this file once did, rounds twice: about 1.5 values in a million came out
// one unit off in the last digit.) The exact product comes from Dekker's two-product, so the
// common case stays a few multiplications and an integer print, about three times faster than
// std::to_chars with a precision; products of 2^52 and more, values beyond +-9e12 (never inside
// an arena) and non-finite values go to std::to_chars (the latter two in shortest round-trip
// form: "nan", "inf", exponent form), so a field never takes more than 40 bytes.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace cmasim {

inline constexpr double kPow10[] = {1.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};

// a * b = p + e exactly (Dekker's two-product with Veltkamp's split; no fused multiply-add, so
// it is the same on every x86-64). Exact unless the product underflows.
inline void two_product(double a, double b, double& p, double& e) {
  constexpr double kSplit = 134217729.0;  // 2^27 + 1
  p = a * b;
  const double ca = kSplit * a, a_hi = ca - (ca - a), a_lo = a - a_hi;
  const double cb = kSplit * b, b_hi = cb - (cb - b), b_lo = b - b_hi;
  e = ((a_hi * b_hi - p) + a_hi * b_lo + a_lo * b_hi) + a_lo * b_lo;
}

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

// Writes `v` with `decimals` (0..9) places into `out` (room for 40 bytes); returns the end. A
// value that rounds to zero is written without a sign ("0.000000", never "-0.000000").
inline char* format_fixed(char* out, double v, int decimals) {
  if (!(std::abs(v) < 9e12)) return std::to_chars(out, out + 40, v).ptr;  // also NaN
  double p, e;
  two_product(std::abs(v), kPow10[decimals], p, e);
  if (!(p < 0x1p52)) {  // the product has no fraction bits left: let to_chars round it
    char* end = std::to_chars(out, out + 40, v, std::chars_format::fixed, decimals).ptr;
    return end;
  }
  // |v| 10^d = p + e exactly, |e| <= ulp(p) / 2, and the fraction f of p is a multiple of
  // ulp(p) <= 1/2: f + e is below 1/2 exactly when f is, above it exactly when f is, and at
  // f = 1/2 the sign of e decides (e = 0: a true tie, to even).
  const double whole = std::floor(p);
  const double f = p - whole;  // exact
  auto mag = static_cast<std::uint64_t>(whole);
  if (f > 0.5 || (f == 0.5 && (e > 0.0 || (e == 0.0 && (mag & 1) != 0)))) ++mag;
  // Digits of the integer part and the fraction, zero-padded to `decimals` places.
  char digits[32];
  char* const end = digits + sizeof digits;
  char* first = write_digits_backwards(end, mag);
  while (end - first < decimals + 1) *--first = '0';
  const int n = static_cast<int>(end - first);
  char* o = out;
  if (v < 0 && mag != 0) *o++ = '-';
  std::memcpy(o, first, n - decimals);
  o += n - decimals;
  if (decimals > 0) {
    *o++ = '.';
    std::memcpy(o, end - decimals, decimals);
    o += decimals;
  }
  return o;
}

// Writes an integer; returns the end.
inline char* format_int(char* out, long long v) {
  return std::to_chars(out, out + 24, v).ptr;
}

}  // namespace cmasim
