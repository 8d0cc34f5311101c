#pragma once
// Reads a name under the one rule of cmasim/spec/names.hpp, so that the world, its communities,
// models, cameras and sensors are checked alike and reported alike.
#include <optional>
#include <string>
#include <string_view>

#include "loader/yaml_reader.hpp"

namespace cmasim::loader {

// The name at `node`, or nullopt after an error there: "a community's name 'a\x1b[2J' must be
// 1-64 bytes of UTF-8 ... : it contains a control character at byte 2". `whose` is "a
// community's", "the world's", ...
std::optional<std::string> read_name(Reader& r, const YAML::Node& node, std::string_view whose);

// The same check for a name that came from elsewhere (a model's file name stem), reported at
// `at`. True if the name follows the rule.
bool check_name(Reader& r, const SourceLoc& at, const std::string& name, std::string_view whose);

// `s` in quotes for a message, printable (cmasim/spec/names.hpp) and cut after 60 bytes.
std::string quoted_name(std::string_view s);

}  // namespace cmasim::loader
