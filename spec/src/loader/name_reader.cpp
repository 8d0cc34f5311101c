#include "loader/name_reader.hpp"

#include "cmasim/spec/names.hpp"

namespace cmasim::loader {

std::string quoted_name(std::string_view s) {
  constexpr std::size_t kShown = 60;
  return "'" + printable(s.substr(0, kShown)) + (s.size() > kShown ? "...'" : "'");
}

bool check_name(Reader& r, const SourceLoc& at, const std::string& name, std::string_view whose) {
  const std::string why = name_problem(name);
  if (why.empty()) return true;
  r.error(at, std::string(whose) + " name " + quoted_name(name) + " must be 1-" +
                  std::to_string(kMaxNameBytes) +
                  " bytes of UTF-8 without control characters, '/' or '\\', and not '.' or "
                  "'..' (see 'Names' in docs/world-format.md): " +
                  why);
  return false;
}

std::optional<std::string> read_name(Reader& r, const YAML::Node& node, std::string_view whose) {
  auto s = r.string(node, "name");
  if (!s) return std::nullopt;
  if (!check_name(r, r.loc(node), *s, whose)) return std::nullopt;
  return s;
}

}  // namespace cmasim::loader
