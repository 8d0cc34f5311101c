#include "arg_checks.hpp"

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace cmasim::cli {
namespace {

std::string human(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

CLI::Validator number_in(double lo, double hi, bool lo_open, std::string_view unit_view) {
  const std::string unit = unit_view.empty() ? "" : " " + std::string(unit_view);
  const std::string range = (lo_open ? "(" : "[") + human(lo) + ", " + human(hi) + "]" + unit;
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0.0;
        const char* b = text.data();
        const char* e = b + text.size();
        const auto [end, ec] = std::from_chars(b, e, v);
        if (text.empty() || ec != std::errc() || end != e || !std::isfinite(v))
          return "must be a number in " + range + ", got '" + text + "'";
        if ((lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi))
          return "must be in " + range + ", got " + human(v);
        return {};
      },
      "NUMBER in " + range);
}

CLI::Validator integer_in(long long lo, long long hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        long long v = 0;
        const char* b = text.data();
        const char* e = b + text.size();
        const auto [end, ec] = std::from_chars(b, e, v);
        if (text.empty() || ec != std::errc() || end != e)
          return "must be an integer in " + range + ", got '" + text + "'";
        if (v < lo || v > hi) return "must be in " + range + ", got " + text;
        return {};
      },
      "INT in " + range);
}

std::optional<std::uint64_t> parse_seed(const std::string& text, std::string& error) {
  std::uint64_t v = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  const auto [end, ec] = std::from_chars(b, e, v);
  if (digits && ec == std::errc::result_out_of_range) {
    error = "--seed must be in [0, 2^64 - 1], got " + text;
    return std::nullopt;
  }
  if (!digits || ec != std::errc() || end != e) {
    error = "--seed must be an integer in [0, 2^64 - 1] (decimal digits only), got '" + text + "'";
    return std::nullopt;
  }
  return v;
}

CLI::Option* add_seed_option(CLI::App* cmd, std::string& text, const std::string& help) {
  return cmd->add_option("--seed", text, help)
      ->check(CLI::Validator(
          [](std::string& t) -> std::string {
            std::string error;
            return parse_seed(t, error) ? std::string() : error.substr(7);  // drop "--seed "
          },
          "INT in [0, 2^64 - 1]"));
}

LoadOptions load_options(const CLI::Option* duration_opt, double duration,
                         const CLI::Option* seed_opt, const std::string& seed_text) {
  LoadOptions load;
  if (duration_opt->count() > 0) load.duration = duration;
  if (seed_opt->count() > 0) {
    std::string error;
    load.seed = parse_seed(seed_text, error);
  }
  return load;
}

std::string closest_match(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = 3;
  for (const std::string& c : candidates) {
    // Levenshtein distance, two rows.
    std::vector<std::size_t> prev(c.size() + 1), cur(c.size() + 1);
    for (std::size_t j = 0; j <= c.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= word.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= c.size(); ++j)
        cur[j] = std::min(
            {prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (word[i - 1] == c[j - 1] ? 0u : 1u)});
      std::swap(prev, cur);
    }
    if (prev[c.size()] < best_d) best_d = prev[c.size()], best = c;
  }
  return best;
}

bool world_argument_ok(const CLI::Option* opt, const std::string& value) {
  if (opt->count() > 0 && value.empty()) {
    std::cerr << "cmasim: error: the world file name is empty (an unset shell variable?); omit "
                 "it to run the embedded default world\n";
    return false;
  }
  return true;
}

}  // namespace cmasim::cli
