#pragma once
// Scratch directories and spec files for the sweep tests.
#include <filesystem>
#include <fstream>
#include <string>

#include "cmasim/spec/diagnostics.hpp"

namespace cmasim::sweep::testing {

inline std::filesystem::path scratch(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("cmasim-sweep-test-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

// Writes `text` as DIR/name and returns its path. The tiny world is at DIR/tiny.yaml.
inline std::string write_spec(const std::filesystem::path& dir, const std::string& name,
                              const std::string& text) {
  std::filesystem::copy_file(std::string(CMASIM_SOURCE_DIR) + "/tests/sweep/data/tiny.yaml",
                             dir / "tiny.yaml", std::filesystem::copy_options::overwrite_existing);
  const auto p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

inline std::string all_messages(const Diagnostics& d) {
  std::string s;
  for (const Diagnostic& x : d.all()) s += format_diagnostic(x) + "\n";
  return s;
}

}  // namespace cmasim::sweep::testing
