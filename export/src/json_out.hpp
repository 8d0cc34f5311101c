#pragma once
// JsonOut: appends JSON to a reused string, without a DOM: numbers in their shortest exact form
// (std::to_chars), strings escaped, and the Foxglove composite types (time, vector, quaternion,
// colour, pose). The writer thread formats every message through one of these, so a message
// costs no allocation once the string has grown to its size.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim::exports {

struct Rgba01 {
  double r = 1, g = 1, b = 1, a = 1;
};

class JsonOut {
 public:
  std::string& str() { return s_; }
  void clear() { s_.clear(); }

  JsonOut& raw(std::string_view v) {
    s_.append(v);
    return *this;
  }
  JsonOut& key(std::string_view k) {  // "k": (k is a plain identifier)
    s_.push_back('"');
    s_.append(k);
    s_.append("\":");
    return *this;
  }
  // Shortest round-trip form (exact, but up to 17 digits and slow).
  JsonOut& num(double v) {
    if (!std::isfinite(v)) v = 0.0;  // JSON has no NaN; the CSV keeps the raw value
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    s_.append(buf, r.ptr);
    return *this;
  }
  // Fixed point with at most `decimals` (<= 9) decimals, trailing zeros dropped: the CSV files'
  // precision, at a fraction of the bytes and the time of the shortest form.
  JsonOut& fixed(double v, int decimals) {
    static constexpr double kScale[] = {1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
    if (!std::isfinite(v)) v = 0.0;
    const double scaled = v * kScale[decimals];
    if (!(std::abs(scaled) < 9e18)) return num(v);
    long long q = std::llround(scaled);
    char buf[32];
    char* end = buf + sizeof buf;
    char* p = end;
    const bool negative = q < 0;
    unsigned long long u =
        negative ? 0ull - static_cast<unsigned long long>(q) : static_cast<unsigned long long>(q);
    int d = decimals;
    while (d > 0 && u % 10 == 0) {  // drop trailing zeros
      u /= 10;
      --d;
    }
    for (int i = 0; i < d; ++i, u /= 10) *--p = static_cast<char>('0' + u % 10);
    if (d > 0) *--p = '.';
    do {
      *--p = static_cast<char>('0' + u % 10);
      u /= 10;
    } while (u > 0);
    if (negative && !(p[0] == '0' && p + 1 == end)) *--p = '-';
    s_.append(p, end);
    return *this;
  }
  JsonOut& integer(long long v) {
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    s_.append(buf, r.ptr);
    return *this;
  }
  JsonOut& boolean(bool v) { return raw(v ? "true" : "false"); }
  JsonOut& string(std::string_view v) {
    s_.push_back('"');
    for (char c : v) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '"' || c == '\\') {
        s_.push_back('\\');
        s_.push_back(c);
      } else if (u < 0x20) {
        static constexpr char kHex[] = "0123456789abcdef";
        s_.append("\\u00");
        s_.push_back(kHex[u >> 4]);
        s_.push_back(kHex[u & 15]);
      } else {
        s_.push_back(c);
      }
    }
    s_.push_back('"');
    return *this;
  }
  // {"sec":..,"nsec":..} of a time in nanoseconds.
  JsonOut& time(std::uint64_t ns) {
    raw("{\"sec\":").integer(static_cast<long long>(ns / 1000000000u));
    return raw(",\"nsec\":").integer(static_cast<long long>(ns % 1000000000u)).raw("}");
  }
  JsonOut& vec3(double x, double y, double z) {  // 1e-6 (m, m/s, rad/s), as the CSV files
    raw("{\"x\":").fixed(x, 6).raw(",\"y\":").fixed(y, 6).raw(",\"z\":").fixed(z, 6);
    return raw("}");
  }
  JsonOut& vec3(const Vec3& v) { return vec3(v.x(), v.y(), v.z()); }
  JsonOut& quat(const Quat& q) {
    raw("{\"x\":").fixed(q.x(), 9).raw(",\"y\":").fixed(q.y(), 9).raw(",\"z\":");
    return fixed(q.z(), 9).raw(",\"w\":").fixed(q.w(), 9).raw("}");
  }
  JsonOut& color(const Rgba01& c) {
    raw("{\"r\":").fixed(c.r, 4).raw(",\"g\":").fixed(c.g, 4).raw(",\"b\":").fixed(c.b, 4);
    return raw(",\"a\":").fixed(c.a, 4).raw("}");
  }
  JsonOut& pose(const Vec3& p, const Quat& q) {
    raw("{\"position\":").vec3(p).raw(",\"orientation\":").quat(q);
    return raw("}");
  }

 private:
  std::string s_;
};

// Nanoseconds of a simulated time (MCAP log times; the run starts at 0).
inline std::uint64_t to_ns(double t_s) {
  return t_s <= 0.0 ? 0u : static_cast<std::uint64_t>(std::llround(t_s * 1e9));
}

}  // namespace cmasim::exports
