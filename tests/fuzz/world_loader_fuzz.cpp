// libFuzzer target for the world loader: any bytes must either load, with no error, or fail
// with at least one located error (`file:line:col: error:`); never crash, hang or leak.
// Run it through tools/fuzz.sh; docs/fuzzing.md explains the setup.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "cmasim/spec/world_loader.hpp"
#include "line_lengths.hpp"

namespace {

[[noreturn]] void fail(const char* what, const cmasim::Diagnostics& diag) {
  std::fprintf(stderr, "world_loader_fuzz: %s\n", what);
  for (const cmasim::Diagnostic& d : diag.all())
    std::fprintf(stderr, "  %s\n", cmasim::format_diagnostic(d).c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string kName = "fuzz.yaml";
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::vector<std::size_t> line_bytes = line_lengths(text);

  cmasim::Diagnostics diag;
  // The guidance is searched on small grids only: a field of millions of cells is legitimate
  // work of seconds, which the fuzzer's 5 s limit (under ASan) would report as a hang.
  cmasim::LoadOptions options;
  options.max_guidance_search_cells = std::int64_t{1} << 16;
  const auto world = cmasim::load_world_text(text, kName, CMASIM_FUZZ_BASE_DIR, options, diag);
  if (world && diag.has_errors()) fail("a world was returned together with errors", diag);
  if (!world && !diag.has_errors()) fail("no world and no error", diag);
  if (world) return 0;

  // Errors in the fuzzed text itself must point into it; errors in files it names (models,
  // meshes) carry those files' names.
  bool located = false;
  for (const cmasim::Diagnostic& d : diag.all()) {
    if (d.severity != cmasim::Severity::Error) continue;
    if (d.message.empty()) fail("an error without a message", diag);
    if (d.loc.file != kName) {
      located = located || !d.loc.file.empty();
      continue;
    }
    if (d.loc.line < 1 || d.loc.column < 1) continue;
    if (static_cast<std::size_t>(d.loc.line) > line_bytes.size())
      fail("an error located past the last line", diag);
    if (static_cast<std::size_t>(d.loc.column) > line_bytes[d.loc.line - 1] + 1)
      fail("an error located past the end of its line", diag);
    located = true;
  }
  if (!located) fail("no error names a line and column", diag);
  return 0;
}
