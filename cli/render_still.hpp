#pragma once
// `cmasim render W --at T --camera C --out still.png`: steps the world to simulated time T
// (no result files) and renders one picture.
#include <string>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim::cli {

// Returns an exit code (commands.hpp). Prints errors to stderr. `at_s` must be at most the
// run's duration (the caller checks). An existing `out_png` is replaced only with `force`.
int render_still(const WorldSpec& spec, double at_s, const std::string& camera, int width,
                 int height, const std::string& out_png, bool force);

}  // namespace cmasim::cli
