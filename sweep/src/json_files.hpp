#pragma once
// The JSON files of a sweep folder (sweep.json, shards/*.json, runs/<hash>/result.json and
// summary.json), read through the folder's fd: never through a link, never blocking on a FIFO,
// never more than a bound fixed before the first byte (shard_file.hpp), then parsed bounded.
#include <cstdint>
#include <optional>
#include <string>

#include "cmasim/spec/diagnostics.hpp"
#include "records.hpp"

namespace cmasim::sweep {

// Reads `name` of the folder `dirfd` (shown as `display` in messages) and parses it. nullopt if
// it is missing (`missing` set), not a regular file, larger than `max_bytes` or not JSON: with
// the problem in `diag` when given (missing files too).
std::optional<Json> read_json_at(int dirfd, const std::string& name, std::uint64_t max_bytes,
                                 const std::string& display, Diagnostics* diag,
                                 bool* missing = nullptr);

// The text of `name` (as read_json_at, unparsed).
std::optional<std::string> read_text_at(int dirfd, const std::string& name, std::uint64_t max_bytes,
                                        const std::string& display, Diagnostics* diag,
                                        bool* missing = nullptr);

}  // namespace cmasim::sweep
