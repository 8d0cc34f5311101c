// libFuzzer target for the merge's parsing and checking of a shard file (sweep/src/shard_file.cpp)
// and the tables made of its records (sweep.csv, sweep.md). Any bytes must either give a shard
// whose every record passes the checks, with no error, or fail with at least one error located
// inside the bytes; never crash, hang, leak or allocate without bound. A shard that passes is
// parsed once more against its own header as sweep.json (it must pass again), and its records
// are tabulated. Run it through tools/fuzz.sh; docs/fuzzing.md explains the setup.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "line_bytes.hpp"
#include "records.hpp"
#include "shard_file.hpp"

namespace cmasim::sweep {
// sweep.png needs the renderer, which the fuzz build leaves out; the tables' text is fuzzed.
void write_box_plots(const std::string&, const TableInfo&, const std::vector<Json>&) {}
}  // namespace cmasim::sweep

namespace {

using cmasim::Diagnostics;

[[noreturn]] void fail(const char* what, const Diagnostics& diag) {
  std::fprintf(stderr, "shard_merge_fuzz: %s\n", what);
  for (const cmasim::Diagnostic& d : diag.all())
    std::fprintf(stderr, "  %s\n", cmasim::format_diagnostic(d).c_str());
  std::abort();
}

// Every located error of `file` points at a line of `text` and at most one past its end.
void check_located(std::string_view text, const std::string& file, const Diagnostics& diag) {
  const std::vector<std::size_t> line_bytes = cmasim::fuzz::line_bytes(text);
  bool any = false;
  for (const cmasim::Diagnostic& d : diag.all()) {
    if (d.severity != cmasim::Severity::Error) continue;
    any = true;
    if (d.message.empty()) fail("an error without a message", diag);
    if (d.loc.file != file) fail("an error in another file", diag);
    if (d.loc.line < 1) continue;
    if (static_cast<std::size_t>(d.loc.line) > line_bytes.size())
      fail("an error located past the last line", diag);
    if (d.loc.column < 1 || static_cast<std::size_t>(d.loc.column) > line_bytes[d.loc.line - 1] + 1)
      fail("an error located past the end of its line", diag);
  }
  if (!any) fail("no result and no error", diag);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cmasim::sweep;
  static const std::string kName = "shard-1-of-1.json";
  const std::string_view text(reinterpret_cast<const char*>(data), size);

  Diagnostics manifest_diag;
  if (!parse_manifest(text, kName, manifest_diag)) check_located(text, kName, manifest_diag);

  Diagnostics diag;
  const auto shard = parse_shard(text, kName, nullptr, diag);
  if (!shard) {
    check_located(text, kName, diag);
    return 0;
  }
  if (diag.has_errors()) fail("a shard was returned together with errors", diag);
  for (const Json& r : shard->results)
    if (!record_problem(r, shard->sweep.parameters).empty())
      fail("a record that fails its checks was returned", diag);
  Diagnostics again;
  if (!parse_shard(text, kName, &shard->sweep, again))
    fail("a shard does not pass against its own header", again);
  const TableInfo info{shard->sweep.spec, shard->sweep.fingerprint, shard->sweep.runs,
                       shard->sweep.parameters, shard->sweep.metrics};
  const std::string csv = sweep_csv(info, shard->results);
  const std::string md = sweep_markdown(info, shard->results, shard->complete);
  if (csv.empty() || md.empty()) fail("empty tables", diag);
  return 0;
}
