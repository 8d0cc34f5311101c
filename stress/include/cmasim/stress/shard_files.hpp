#pragma once
// What `cmasim stress --merge` brings along from each shard folder beside the merged report:
// the fail_<seed>.yaml files and the meshes they use (models/...). The shard folders are input
// (possibly crafted): only regular files are copied, never a link, a FIFO or a device, each of
// at most the size the loader would read, and they are written through the output folder's fd
// (docs/security.md), never with std::filesystem::copy, which follows links at the destination.
#include <string>

#include "cmasim/outdir/output_dir.hpp"

namespace cmasim::stress {

// Copies SHARD/fail_*.yaml and the regular files under SHARD/models/ into `out` (models/ created
// folder by folder with OutputDir::subdir). Entries that are not regular files are skipped.
// Throws std::runtime_error (a file too large or unreadable, a write that fails).
void copy_shard_files(const std::string& shard_dir, const OutputDir& out);

}  // namespace cmasim::stress
