// libFuzzer target for the sweep spec (cmasim sweep SPEC.yaml): any bytes must either load, with
// no error, or fail with at least one error; errors in the spec point inside it; never a crash,
// hang, leak or unbounded memory (issue 26: an alias bomb of 450 bytes reached 17.8 GB).
// The spec is written to <scratch>/sweeps/fuzz.yaml beside a copy of the sweep tests' tiny
// world (tiny.yaml), with <scratch>/worlds the shipped worlds, so the shipped specs
// (`../worlds/...`) and the reproducers (`tiny.yaml`) both name real worlds.
// Run it through tools/fuzz.sh; docs/fuzzing.md explains the setup.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "cmasim/sweep/sweep.hpp"
#include "fuzz_checks.hpp"

namespace {

namespace fs = std::filesystem;

// Runs up to this many are validated (each is a world load): more would make a legitimate
// spec of many cells look like a hang under the fuzzer's 5 s limit.
constexpr int kMaxValidatedRuns = 8;

constexpr const char* kTarget = "sweep_spec_fuzz";

[[noreturn]] void fail(const char* what, const cmasim::Diagnostics& diag) {
  cmasim::fuzz::fail(kTarget, what, diag);
}

// The scratch folder, removed at exit. Never destroyed itself: the exit handler runs after the
// destructors of statics made before it was registered.
const std::string& scratch() {
  static const std::string* const dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("cmasim-sweep-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d / "sweeps");
    fs::copy_file(CMASIM_FUZZ_TINY_WORLD, d / "sweeps" / "tiny.yaml",
                  fs::copy_options::overwrite_existing);
    std::error_code ec;
    fs::create_directory_symlink(CMASIM_FUZZ_WORLDS_DIR, d / "worlds", ec);
    auto* s = new std::string(d.string());
    std::atexit([] {
      std::error_code e;
      fs::remove_all(scratch(), e);
    });
    return s;
  }();
  return *dir;
}

const std::string& spec_path() {
  static const std::string* const path = new std::string(scratch() + "/sweeps/fuzz.yaml");
  return *path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = spec_path();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
  }
  cmasim::Diagnostics diag;
  const auto sweep = cmasim::sweep::Sweep::load(path, diag);
  if (sweep && diag.has_errors()) fail("a sweep was returned together with errors", diag);
  if (!sweep && !diag.has_errors()) fail("no sweep and no error", diag);
  if (sweep) {
    if (sweep->run_count() < 1) fail("a sweep without runs", diag);
    // The world of the first run as world.yaml would hold it, and every run's world loaded.
    (void)sweep->run_world_yaml(0);
    (void)sweep->run(sweep->run_count() - 1);
    if (sweep->run_count() <= kMaxValidatedRuns) {
      cmasim::Diagnostics check;
      if (!sweep->validate(1, 1, check) && !check.has_errors())
        fail("validation failed without an error", check);
    }
    return 0;
  }
  // Errors in the spec itself must point into it.
  cmasim::fuzz::check_error_positions(kTarget, diag, path, text);
  return 0;
}
