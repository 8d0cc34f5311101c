#pragma once
// Reading and parsing files into yaml-cpp documents, with every failure as a diagnostic.
#include "cmasim/spec/yaml.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "cmasim/spec/diagnostics.hpp"

namespace cmasim::loader {

// World and model files larger than this are refused before they are parsed. yaml-cpp holds
// about 100 bytes of memory per byte of a list of obstacle maps, so this bounds the parse to
// ~1.6 GB; 1e5 obstacles written out one per line take ~8 MB.
inline constexpr std::size_t kMaxFileBytes = 16u << 20;

// Reads a whole file; nullopt with `error` set if it cannot be read or is too large.
std::optional<std::string> read_text_file(const std::string& path, std::string& error);

// Parses one YAML document whose top level must be a map; reports syntax errors (at the
// parser's mark), an empty document, binary junk or a non-map top level.
std::optional<YAML::Node> parse_yaml_map(std::string_view text, const std::string& display_name,
                                         std::string_view what, Diagnostics& diag);

}  // namespace cmasim::loader
