#pragma once
// Files compiled into the binary: the default world, the shipped vehicle models and their
// meshes. Paths in the loader name them "<builtin>/" + their path in the project, e.g.
// "<builtin>/models/meshes/quadrotor.obj": the shipped models resolve their meshes against
// "<builtin>/models", the default world against "<builtin>".
#include <span>
#include <string_view>

namespace cmasim {

struct EmbeddedFile {
  std::string_view path;  // relative to the project root, e.g. "models/crazyflie2.yaml"
  std::string_view text;
};

std::span<const EmbeddedFile> embedded_files();

inline constexpr std::string_view kBuiltinPrefix = "<builtin>/";

// The embedded file a "<builtin>/..." path names, or null (also for any other path).
inline const EmbeddedFile* find_builtin_file(std::string_view path) {
  if (!path.starts_with(kBuiltinPrefix)) return nullptr;
  path.remove_prefix(kBuiltinPrefix.size());
  for (const EmbeddedFile& f : embedded_files())
    if (f.path == path) return &f;
  return nullptr;
}

}  // namespace cmasim
