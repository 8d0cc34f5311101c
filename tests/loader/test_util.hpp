#pragma once
// Shared helpers of the loader tests.
#include <gtest/gtest.h>

#include <memory>
#include <sstream>
#include <string>

#include "cmasim/spec/world_loader.hpp"

namespace cmasim::test {

inline std::string data_path(const std::string& rel) {
  return std::string(CMASIM_SOURCE_DIR) + "/tests/data/" + rel;
}

inline std::string dump(const Diagnostics& diag) {
  std::ostringstream os;
  diag.print(os);
  return os.str();
}

// Loads YAML text as if it were the file tests/data/good/inline.yaml.
inline std::unique_ptr<const WorldSpec> load_text(const std::string& yaml, Diagnostics& diag,
                                                  const LoadOptions& options = {}) {
  return load_world_text(yaml, "inline.yaml", data_path("good"), options, diag);
}

// True if some error has this line/column and contains `needle`.
inline bool has_error(const Diagnostics& diag, int line, int column, const std::string& needle) {
  for (const Diagnostic& d : diag.all())
    if (d.severity == Severity::Error && d.loc.line == line && d.loc.column == column &&
        d.message.find(needle) != std::string::npos)
      return true;
  return false;
}

}  // namespace cmasim::test
