#pragma once
// The length in bytes of each line of a fuzz input, for checking that errors point inside it.
#include <cstddef>
#include <string_view>
#include <vector>

namespace cmasim::fuzz {

inline std::vector<std::size_t> line_bytes(std::string_view text) {
  std::vector<std::size_t> lines(1, 0);
  for (char c : text) {
    if (c == '\n')
      lines.push_back(0);
    else
      ++lines.back();
  }
  return lines;
}

}  // namespace cmasim::fuzz
