#pragma once
// The page template, generated at build time by web/tools/build-page.js (replay_template.cpp).
#include <string_view>

namespace cmasim::web {

// The whole page; "/*CMASIM_RUN_DATA*/" marks where the run's JSON goes.
std::string_view replay_template();

}  // namespace cmasim::web
