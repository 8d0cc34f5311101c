#include "cmasim/spec/closest_match.hpp"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

namespace cmasim {

int edit_distance(std::string_view a, std::string_view b) {
  std::vector<int> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    int diag = row[0];
    row[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::optional<std::string_view> closest_match(std::string_view word,
                                              std::span<const std::string_view> candidates) {
  // A typo changes a few characters: accept up to a third of the word (at least 2). A
  // truncated spelling ("orientation" for "orientation_deg") counts as distance 1. Ties go to
  // the smaller true distance, then to the earlier candidate.
  const int limit = std::max<int>(2, static_cast<int>(word.size()) / 3);
  std::optional<std::string_view> best;
  std::pair<int, int> best_score{limit + 1, 0};
  for (std::string_view c : candidates) {
    const int d = edit_distance(word, c);
    const int score = word.size() >= 4 && c.starts_with(word) ? std::min(d, 1) : d;
    if (std::make_pair(score, d) < best_score) best_score = {score, d}, best = c;
  }
  return best;
}

}  // namespace cmasim
