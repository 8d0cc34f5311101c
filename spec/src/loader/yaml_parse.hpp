#pragma once
// Reading and parsing files into yaml-cpp documents, with every failure as a diagnostic.
#include "cmasim/spec/yaml.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "cmasim/spec/diagnostics.hpp"

namespace cmasim::loader {

// World and model files larger than this are refused before they are parsed; 1e5 obstacles
// written out one per line take ~8 MB.
inline constexpr std::size_t kMaxFileBytes = 16u << 20;
// Nodes (scalars, lists, maps) a file may hold, counted from the parser's events before any tree
// is built, each alias as the nodes it repeats (what a walk of the tree visits). The file size
// alone does not bound memory: yaml-cpp spends ~500 bytes per node, and 16 MiB of `[1,1,...` is 8
// million nodes (4 GB). 1e5 obstacles of 8 to 12 nodes each fit. docs/security.md gives the
// measured peak memory; tests/loader check it under `ulimit -v`.
inline constexpr std::size_t kMaxYamlNodes = 2'000'000;

// Whether `path` is a regular file of at most `max_bytes`; else `error` says precisely what it
// is ("'P' is a directory, not a file", "'P' not found (no such file)", a FIFO, a device, too
// large, permission denied). Never opens it (a FIFO would block).
bool stat_regular_file(const std::string& path, std::uint64_t max_bytes, std::uint64_t& size,
                       std::string& error);
// Reads up to `max_bytes` of a regular file (O_NONBLOCK, re-checked after opening); false with
// `error` set if it cannot be read or holds more than `max_bytes`.
bool read_whole_file(const std::string& path, std::uint64_t max_bytes, std::string& text,
                     std::string& error);

// Reads a whole file; nullopt with `error` set if it cannot be read or is too large.
std::optional<std::string> read_text_file(const std::string& path, std::string& error);

// Parses one YAML document whose top level must be a map; reports syntax errors (at the
// parser's mark), an empty document, binary junk or a non-map top level.
std::optional<YAML::Node> parse_yaml_map(std::string_view text, const std::string& display_name,
                                         std::string_view what, Diagnostics& diag);

}  // namespace cmasim::loader
