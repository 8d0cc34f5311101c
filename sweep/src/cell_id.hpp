#pragma once
// A run's identity: the hash that names its folder runs/<hash>/ (docs/sweep.md), computed from
// the cell alone, so that the merge can check a shard's record against its own world, values
// and seed.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace cmasim::sweep {

std::string sha256_hex(const std::string& bytes);

// 16 hex digits of SHA-256 of the world as the spec writes it, the cell's key=value pairs
// (`params`, sorted by key, only the keys the cell sets) and the seed. Length-prefixed, so no
// two different cells spell the same bytes.
std::string cell_hash(const std::string& world,
                      const std::vector<std::pair<std::string, std::string>>& params,
                      std::uint64_t seed);

}  // namespace cmasim::sweep
