#include "loader/yaml_parse.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/depthguard.h>

#include "loader/yaml_reader.hpp"

namespace cmasim::loader {

std::optional<std::string> read_text_file(const std::string& path, std::string& error) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
    error = "'" + path + "' is not a regular file";
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot open '" + path + "'";
    return std::nullopt;
  }
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) {
    error = "cannot read '" + path + "'";
    return std::nullopt;
  }
  if (static_cast<std::size_t>(size) > kMaxFileBytes) {
    error = "'" + path + "' is " + std::to_string(size) + " bytes, more than the " +
            std::to_string(kMaxFileBytes) + " allowed";
    return std::nullopt;
  }
  in.seekg(0, std::ios::beg);
  std::string text(static_cast<std::size_t>(size), '\0');
  if (!in.read(text.data(), size)) {
    error = "cannot read '" + path + "'";
    return std::nullopt;
  }
  return text;
}

std::optional<YAML::Node> parse_yaml_map(std::string_view text, const std::string& display_name,
                                         std::string_view what, Diagnostics& diag) {
  Reader r(display_name, diag);
  SourceLoc start = r.loc(YAML::Mark());  // line 1, column 1
  if (text.size() > kMaxFileBytes) {
    diag.error(start, "the " + std::string(what) + " is larger than " +
                          std::to_string(kMaxFileBytes) + " bytes");
    return std::nullopt;
  }
  // yaml-cpp reads NUL as the end of input and mis-positions some control bytes: refuse them
  // up front, at their own position.
  int line = 1, col = 1;
  for (unsigned char c : text) {
    if (c == 0 || (c < 0x20 && c != '\n' && c != '\r' && c != '\t') || c == 0x7f) {
      diag.error({display_name, line, col}, "the " + std::string(what) +
                                                " is not text: control byte 0x" +
                                                (std::ostringstream() << std::hex << int(c)).str());
      return std::nullopt;
    }
    if (c == '\n') {
      ++line, col = 1;
    } else {
      ++col;
    }
  }
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::DeepRecursion& e) {
    diag.error(r.loc(e.mark),
               "YAML syntax error: nested more than " + std::to_string(e.depth()) + " levels deep");
    return std::nullopt;
  } catch (const YAML::Exception& e) {
    diag.error(r.loc(e.mark), "YAML syntax error: " + e.msg);
    return std::nullopt;
  } catch (const std::exception& e) {
    diag.error(start, std::string("cannot parse the ") + std::string(what) + ": " + e.what());
    return std::nullopt;
  }
  if (!root.IsDefined() || root.IsNull()) {
    diag.error(start, "the " + std::string(what) + " is empty: expected a map of keys");
    return std::nullopt;
  }
  if (!root.IsMap()) {
    diag.error(r.loc(root), "the top level of the " + std::string(what) +
                                " must be a map of keys, got " + describe_node(root));
    return std::nullopt;
  }
  return root;
}

}  // namespace cmasim::loader
