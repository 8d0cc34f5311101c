#pragma once
// Fixed-point formatting for output rows: a value rounded to `decimals` places, trailing zeros
// kept so every column has a fixed number of decimals. std::to_chars(..., fixed, decimals) does
// the rounding, which is correct by construction (the exact binary value rounded to nearest,
// halfway cases to even, as printf("%.*f") writes it). Two things are added: a value that rounds
// to zero is written without a sign ("0.000000", never "-0.000000"), and values beyond +-9e12
// (never inside an arena) and non-finite ones are written in shortest round-trip form ("nan",
// "inf", exponent form), so a field never takes more than 40 bytes.
//
// Speed (make bench, fixed_format_bench): about 45 ns a field at 6 decimals, three times the
// hand-written method this replaced (scaling by Dekker's exact product and printing an
// integer, correctly rounded too, but clever code where a library call does). Fields are
// formatted on the recorder's writer thread, beside the simulation: its time does not show in
// the run's (measured on swarm-arena-v1 at 100 x 200 and 1000 x 1000 with cmasim run).
#include <charconv>
#include <cmath>
#include <cstring>

namespace cmasim {

// Writes `v` with `decimals` (0..9) places into `out` (room for 40 bytes); returns the end.
inline char* format_fixed(char* out, double v, int decimals) {
  if (!(std::abs(v) < 9e12)) return std::to_chars(out, out + 40, v).ptr;  // also NaN
  char* end = std::to_chars(out, out + 40, v, std::chars_format::fixed, decimals).ptr;
  if (out[0] == '-') {  // "-0.000": only zeros follow the sign
    const char* c = out + 1;
    while (c < end && (*c == '0' || *c == '.')) ++c;
    if (c == end) {
      std::memmove(out, out + 1, static_cast<std::size_t>(end - out - 1));
      --end;
    }
  }
  return end;
}

// Writes an integer; returns the end.
inline char* format_int(char* out, long long v) {
  return std::to_chars(out, out + 24, v).ptr;
}

}  // namespace cmasim
