#pragma once
// The loader draws from the project's generator (cmasim/engine/rng.hpp).
#include "cmasim/engine/rng.hpp"

namespace cmasim::loader {
using cmasim::splitmix64;
using cmasim::Xoshiro256;
}  // namespace cmasim::loader
