#pragma once
// Worlds from YAML trees that a tool has assembled, e.g. `cmasim sweep`, which puts a sweep
// spec's values into a world file's tree. The world loader checks such a tree exactly as it
// checks a file, and a locator tells it which file each node came from, so every diagnostic
// still points at the line that wrote the value. The caller brings yaml-cpp; this header only
// names its node type.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "cmasim/spec/diagnostics.hpp"
#include "cmasim/spec/world_loader.hpp"

namespace YAML {
class Node;
}

namespace cmasim {

// Where `node` was written; nullopt: in the file being loaded (its own mark is used).
using YamlNodeLocator = std::function<std::optional<SourceLoc>(const YAML::Node&)>;

// Reads a file and parses it as world files are parsed: size bound, text checks (UTF-8, no
// binary), YAML syntax errors at their mark, a map at the top level. `what` names the file in
// messages ("sweep spec"). False, with every problem in `diag`, if it is not such a file.
bool parse_yaml_map_file(const std::string& path, std::string_view what, YAML::Node& out,
                         Diagnostics& diag);

// Loads a world from a parsed tree, with the same checks as load_world_text. Nodes for which
// `locate` gives a location are reported there; all others at `display_name`:line:col.
std::unique_ptr<const WorldSpec> load_world_tree(const YAML::Node& root,
                                                 const std::string& display_name,
                                                 const std::string& base_dir,
                                                 const LoadOptions& options, Diagnostics& diag,
                                                 const YamlNodeLocator& locate = {});

}  // namespace cmasim
