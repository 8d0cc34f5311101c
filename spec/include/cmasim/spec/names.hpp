#pragma once
// The one rule for every name a world gives: the world's `name`, communities, vehicle models,
// cameras and sensors. A name reaches terminals (run's summary, diagnostics), CSV rows,
// summary.json, scene.json, MCAP topics and file names (tum/<community>_<id>.txt,
// depth/<sensor>/, frames/<camera>/), so it must be harmless in all of them: 1 to kMaxNameBytes
// bytes of valid UTF-8, without control characters (C0, DEL, C1), Unicode direction overrides,
// '/' or '\', and not '.' or '..' (docs/world-format.md, "Names").
#include <cstddef>
#include <string>
#include <string_view>

namespace cmasim {

inline constexpr std::size_t kMaxNameBytes = 64;

// Empty if `name` follows the rule; else why not, e.g. "it contains a control character
// (byte 0x1b at byte 3)".
std::string name_problem(std::string_view name);

// `text` safe to print on a terminal: control characters (C0, DEL, C1), direction overrides and
// bytes that are not UTF-8 become \xNN; everything else (including '\n'-free UTF-8) is kept.
std::string printable(std::string_view text);

}  // namespace cmasim
