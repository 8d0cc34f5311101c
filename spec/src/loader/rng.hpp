#pragma once
// The loader draws from the project's generator (cmasim/spec/rng.hpp).
#include "cmasim/spec/rng.hpp"

namespace cmasim::loader {
using cmasim::splitmix64;
using cmasim::Xoshiro256;
}  // namespace cmasim::loader
