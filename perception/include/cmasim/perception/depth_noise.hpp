#pragma once
// The Kinect V1's depth noise, modelled where it arises: in disparity. Structured light measures
// the disparity k = C / Z (C = 8 fx b, k in 1/8 px); the device adds noise to k and reports an
// integer step of it. So:
//   k = C / Z + N(0, sigma^2),  k_q = round(k - phi) + phi,  Z_measured = C / k_q,
// with a per-device quantisation phase phi in [0, 1). Depth levels are then C/k - C/(k+1) ~ Z^2/C
// apart (10.9 mm at 1.94 m, 12.8 mm at 2.10 m), and sigma_Z ~ sqrt(sigma^2 + 1/12) Z^2 / C
// = 1.45e-3 Z^2 for sigma = 0.41, the Khoshelham & Oude Elberink (2012) 1.425e-3 Z^2 within 2%.
//
// Seeded: a frame's noise is a function of (seed, frame index) alone, so the same seed gives
// identical frames in any order and on any machine (no std:: distributions).
#include <array>
#include <cstdint>

#include "cmasim/spec/rng.hpp"

namespace cmasim::perception {

// Standard normal deviates from a 4096-entry inverse-CDF table with linear interpolation: two
// per 64-bit draw, ~2 ns each (a frame needs 307 200). The table is exact at its knots; the
// tails beyond |x| = 3.67 (probability 2.4e-4) are clipped to the last knot, which lowers the
// variance by 0.2% (measured in tests).
class NormalTable {
 public:
  NormalTable();
  // A deviate from 32 uniform bits.
  float operator()(std::uint32_t bits) const {
    const std::uint32_t i = bits >> 20;  // 12 bits: the interval
    const float f = static_cast<float>(bits & 0xFFFFFu) * (1.0f / 1048576.0f);
    return knots_[i] + f * (knots_[i + 1] - knots_[i]);
  }

 private:
  std::array<float, 4097> knots_{};
};

class DisparityNoise {
 public:
  // phase in [0, 1): the device's quantisation phase; sigma in 1/8 px.
  DisparityNoise(double C, double sigma, double phase) : C_(C), sigma_(sigma), phase_(phase) {}
  double C() const { return C_; }
  double sigma() const { return sigma_; }
  double phase() const { return phase_; }
  // The measured depth for true depth z > 0 and a standard normal deviate n.
  double measure(double z, double n) const;
  // The measured depth without random noise (the quantised level z falls on).
  double quantise(double z) const;
  // The quantisation step (distance between adjacent levels) at depth z: C/k - C/(k+1).
  double step_at(double z) const;
  // The depth of level i (an integer): C / (i + phase), or 0 if that disparity is not positive.
  double level_depth(double i) const {
    const double kq = i + phase_;
    return kq > 0.0 ? C_ / kq : 0.0;
  }

 private:
  double C_, sigma_, phase_;
};

// The per-frame stream of a sensor: frame f of seed s.
inline Xoshiro256 frame_stream(std::uint64_t seed, std::uint64_t frame) {
  return Xoshiro256(seed, 0x6B696E656374ull + frame);  // "kinect" + frame
}
// The device's quantisation phase, from its seed alone.
double device_phase(std::uint64_t seed);

}  // namespace cmasim::perception
