// libFuzzer target for the world loader: any bytes must either load, with no error, or fail
// with at least one located error (`file:line:col: error:`); never crash, hang or leak.
// Run it through tools/fuzz.sh; docs/fuzzing.md explains the setup.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "cmasim/spec/world_loader.hpp"
#include "fuzz_checks.hpp"

namespace {

constexpr const char* kTarget = "world_loader_fuzz";

[[noreturn]] void fail(const char* what, const cmasim::Diagnostics& diag) {
  cmasim::fuzz::fail(kTarget, what, diag);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string kName = "fuzz.yaml";
  const std::string_view text(reinterpret_cast<const char*>(data), size);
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
  bool located = cmasim::fuzz::check_error_positions(kTarget, diag, kName, text);
  for (const cmasim::Diagnostic& d : diag.all())
    located = located ||
              (d.severity == cmasim::Severity::Error && d.loc.file != kName && !d.loc.file.empty());
  if (!located) fail("no error names a line and column", diag);
  return 0;
}
