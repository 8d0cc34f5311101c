#pragma once
// `record:` and `render:` blocks.
#include "loader/yaml.hpp"

#include "cmasim/spec/world_spec.hpp"
#include "loader/yaml_reader.hpp"

namespace cmasim::loader {

void read_record(Reader& r, const YAML::Node& n, RecordSpec& out);
void read_render(Reader& r, const YAML::Node& n, RenderSpec& out);

}  // namespace cmasim::loader
