#pragma once
// What the loader fuzz targets check of the diagnostics of an input they fed: a broken promise
// aborts (libFuzzer keeps the input) with every diagnostic printed.
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "cmasim/spec/diagnostics.hpp"
#include "line_bytes.hpp"

namespace cmasim::fuzz {

[[noreturn]] inline void fail(const char* target, const char* what, const Diagnostics& diag) {
  std::fprintf(stderr, "%s: %s\n", target, what);
  for (const Diagnostic& d : diag.all())
    std::fprintf(stderr, "  %s\n", format_diagnostic(d).c_str());
  std::abort();
}

// Every error has a message, and every error located in `file` (the fuzzed text) points at a
// line that exists and a column at most one past its end. True if one of them names a line
// and a column.
inline bool check_error_positions(const char* target, const Diagnostics& diag,
                                  const std::string& file, std::string_view text) {
  const std::vector<std::size_t> line_bytes = fuzz::line_bytes(text);
  bool located = false;
  for (const Diagnostic& d : diag.all()) {
    if (d.severity != Severity::Error) continue;
    if (d.message.empty()) fail(target, "an error without a message", diag);
    if (d.loc.file != file || d.loc.line < 1 || d.loc.column < 1) continue;
    if (static_cast<std::size_t>(d.loc.line) > line_bytes.size())
      fail(target, "an error located past the last line", diag);
    if (static_cast<std::size_t>(d.loc.column) > line_bytes[d.loc.line - 1] + 1)
      fail(target, "an error located past the end of its line", diag);
    located = true;
  }
  return located;
}

}  // namespace cmasim::fuzz
