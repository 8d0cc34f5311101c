#pragma once
// Files compiled into the binary: the default world and the shipped vehicle models.
#include <span>
#include <string_view>

namespace cmasim {

struct EmbeddedFile {
  std::string_view path;  // relative to the project root, e.g. "models/crazyflie2.yaml"
  std::string_view text;
};

std::span<const EmbeddedFile> embedded_files();

}  // namespace cmasim
