#pragma once
// The length in bytes of each line of a fuzzed text, for checking that the errors a target
// reports point inside it (line <= size(), column <= its length + 1).
#include <cstddef>
#include <string_view>
#include <vector>

inline std::vector<std::size_t> line_lengths(std::string_view text) {
  std::vector<std::size_t> bytes(1, 0);
  for (char c : text) {
    if (c == '\n')
      bytes.push_back(0);
    else
      ++bytes.back();
  }
  return bytes;
}
