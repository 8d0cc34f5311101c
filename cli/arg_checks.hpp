#pragma once
// Command-line values checked as strictly as the same values in a world file, with messages a
// person reads: "--duration must be > 0 s, got -1", never a range ending in a 309-digit number.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cmasim/spec/world_loader.hpp"

namespace CLI {
class App;
class Option;
class Validator;
}  // namespace CLI

namespace cmasim::cli {

// `lo` < value (or <=, if !lo_open) and value <= hi, finite. `unit` is printed after numbers.
CLI::Validator number_in(double lo, double hi, bool lo_open, std::string_view unit);
// An integer in [lo, hi].
CLI::Validator integer_in(long long lo, long long hi);

// A seed: decimal digits only, 0 <= seed <= 2^64 - 1 ("-1" and "18446744073709551616" are
// errors, as they are in a world file). nullopt with `error` set otherwise.
std::optional<std::uint64_t> parse_seed(const std::string& text, std::string& error);
// Adds `--seed` storing its text into `text`, checked by parse_seed.
CLI::Option* add_seed_option(CLI::App* cmd, std::string& text, const std::string& help);

// The world-loading overrides of --duration and --seed (already checked by their validators),
// for the options that were given.
LoadOptions load_options(const CLI::Option* duration_opt, double duration,
                         const CLI::Option* seed_opt, const std::string& seed_text);

// Edit distance, and the closest of `candidates` within 2 edits (empty if none).
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

// The one world argument of run/render: nullopt if omitted (the embedded default world). An
// empty string given explicitly (`cmasim run "$UNSET"`) is an error: prints it, returns false.
bool world_argument_ok(const CLI::Option* opt, const std::string& value);

}  // namespace cmasim::cli
