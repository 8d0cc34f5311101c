#include "json_files.hpp"

#include "cmasim/outdir/read_at.hpp"
#include "shard_file.hpp"

namespace cmasim::sweep {

std::optional<std::string> read_text_at(int dirfd, const std::string& name, std::uint64_t max_bytes,
                                        const std::string& display, Diagnostics* diag,
                                        bool* missing) {
  std::string text, error;
  if (read_regular_at(dirfd, name, max_bytes, text, error, missing)) return text;
  if (diag) diag->error(SourceLoc{display, 0, 0}, error);
  return std::nullopt;
}

std::optional<Json> read_json_at(int dirfd, const std::string& name, std::uint64_t max_bytes,
                                 const std::string& display, Diagnostics* diag, bool* missing) {
  const auto text = read_text_at(dirfd, name, max_bytes, display, diag, missing);
  if (!text) return std::nullopt;
  Diagnostics quiet;
  return parse_bounded_json(*text, display, diag ? *diag : quiet);
}

}  // namespace cmasim::sweep
