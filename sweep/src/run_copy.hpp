#pragma once
// Copying a run's folder runs/<hash>/ from a shard's folder into the merged one: only the files
// a run writes (docs/sweep.md), each a regular file within its bound, never a link, holes kept;
// into runs/<hash>.partial/ first and renamed when whole, so no partial copy keeps the name.
#include <string>

#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/spec/diagnostics.hpp"

namespace cmasim::sweep {

// Copies the run folder `hash` of the folder `from_runs` (an fd, shown as `from_display`) into
// `to_runs`, unless `to_runs` has it already or `from_runs` has none. Entries that are no file
// a run writes are reported as warnings and left; a file a run writes that is not a regular
// file, or too large, is an error and nothing of the run is copied. False after an error.
bool copy_run_folder(int from_runs, const std::string& from_display, const std::string& hash,
                     const OutputDir& to_runs, Diagnostics& diag);

}  // namespace cmasim::sweep
