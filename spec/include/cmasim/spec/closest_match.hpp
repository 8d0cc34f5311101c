#pragma once
// "Did you mean ...?": the candidate a misspelt word most likely meant. One rule for every
// message that suggests a key, a shape or a name (the world loader, sweep specs).
#include <optional>
#include <span>
#include <string_view>

namespace cmasim {

// Levenshtein distance: insertions, deletions and substitutions, each 1.
int edit_distance(std::string_view a, std::string_view b);

// The closest candidate if it is close enough to be a likely typo: up to a third of the word's
// length (at least 2) away, or (for words of 4 or more characters) a truncated spelling of it.
std::optional<std::string_view> closest_match(std::string_view word,
                                              std::span<const std::string_view> candidates);

}  // namespace cmasim
