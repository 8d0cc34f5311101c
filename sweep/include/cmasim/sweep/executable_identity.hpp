#pragma once
// The running executable's identity for a sweep's fingerprint: a rebuilt cmasim may simulate
// differently, so its runs must not be mixed with an older build's.
#include <string>

namespace cmasim::sweep {

// "gnu-build-id:<hex>" from the executable's NT_GNU_BUILD_ID note, which the linker computes
// from the linked contents (Debian's toolchain emits one by default): read from the loaded
// program headers, so nothing is read from disk. Without such a note, "sha256:<hex>" of
// /proc/self/exe (about 0.7 s for a 120 MB debug build, the reason for preferring the note);
// "unknown" if neither is available. Computed once per process.
const std::string& executable_identity();

}  // namespace cmasim::sweep
