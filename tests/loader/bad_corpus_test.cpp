// Every file in tests/data/bad/ must fail to load with the error its first line announces:
//   # expect: [FILE:]LINE:COL: substring
// FILE (the base name of the file the error is in) defaults to the world file itself; COL may
// be `*` for parser errors whose column is yaml-cpp's business. Binary files (random bytes,
// UTF-16) keep that line in a sidecar, `<stem>.expect`. Whatever the file, every error located
// in it must point at a line and column inside it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <vector>

#include "test_util.hpp"

namespace cmasim {
namespace {

struct Expectation {
  std::string file;  // base name, empty = the world file
  int line = 0;
  int column = -1;  // -1 = any
  std::string text;
};

// Parsed by hand: std::regex trips GCC 12's -Wmaybe-uninitialized in sanitizer builds.
std::optional<Expectation> parse_expectation(const std::string& first_line) {
  const std::string prefix = "# expect: ";
  if (!first_line.starts_with(prefix)) return std::nullopt;
  std::string rest = first_line.substr(prefix.size());
  // Up to three ':'-separated fields before ": text"; the file name is the optional first.
  std::vector<std::string> fields;
  while (fields.size() < 3) {
    const auto colon = rest.find(':');
    if (colon == std::string::npos) return std::nullopt;
    fields.push_back(rest.substr(0, colon));
    rest = rest.substr(colon + 1);
    if (rest.starts_with(" ")) break;
  }
  if (!rest.starts_with(" ") || fields.size() < 2) return std::nullopt;
  const auto is_number = [](const std::string& f) {
    return !f.empty() &&
           std::all_of(f.begin(), f.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  Expectation e;
  if (fields.size() == 3) e.file = fields[0];
  const std::string& line = fields[fields.size() - 2];
  const std::string& col = fields[fields.size() - 1];
  if (!is_number(line) || !(is_number(col) || col == "*")) return std::nullopt;
  e.line = std::stoi(line);
  e.column = col == "*" ? -1 : std::stoi(col);
  e.text = rest.substr(1);
  return e;
}

std::vector<std::string> bad_files() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(test::data_path("bad")))
    if (entry.is_regular_file() && entry.path().extension() == ".yaml")
      files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// Length in bytes of every line of a file (the last one may lack its newline).
std::vector<std::size_t> line_lengths(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::size_t> lengths(1, 0);
  for (char c; in.get(c);) {
    if (c == '\n')
      lengths.push_back(0);
    else
      ++lengths.back();
  }
  return lengths;
}

class BadCorpus : public ::testing::TestWithParam<std::string> {};

TEST_P(BadCorpus, FailsWithTheAnnouncedError) {
  const std::string path = GetParam();
  const std::filesystem::path sidecar = std::filesystem::path(path).replace_extension(".expect");
  std::ifstream in(std::filesystem::exists(sidecar) ? sidecar.string() : path, std::ios::binary);
  std::string first;
  std::getline(in, first);
  const auto expect = parse_expectation(first);
  ASSERT_TRUE(expect) << path << ": first line is not '# expect: LINE:COL: text': " << first;

  Diagnostics diag;
  const auto world = load_world_file(path, {}, diag);
  EXPECT_EQ(world, nullptr) << path;
  EXPECT_TRUE(diag.has_errors());
  bool found = false;
  for (const Diagnostic& d : diag.all()) {
    if (d.severity != Severity::Error) continue;
    const std::string want_file = expect->file.empty() ? path : expect->file;
    const bool file_ok = expect->file.empty()
                             ? d.loc.file == path
                             : std::filesystem::path(d.loc.file).filename() == want_file;
    if (file_ok && d.loc.line == expect->line &&
        (expect->column < 0 || d.loc.column == expect->column) &&
        d.message.find(expect->text) != std::string::npos)
      found = true;
  }
  EXPECT_TRUE(found) << path << "\nexpected " << first << "\ngot:\n" << test::dump(diag);

  // Errors point inside the file: a line that exists, a column at most one past its end.
  const std::vector<std::size_t> lines = line_lengths(path);
  bool located = false;
  for (const Diagnostic& d : diag.all()) {
    if (d.severity != Severity::Error) continue;
    located = located || (d.loc.line >= 1 && d.loc.column >= 1);
    if (d.loc.file != path || d.loc.line < 1) continue;
    ASSERT_LE(static_cast<std::size_t>(d.loc.line), lines.size()) << format_diagnostic(d);
    EXPECT_GE(d.loc.column, 1) << format_diagnostic(d);
    EXPECT_LE(static_cast<std::size_t>(d.loc.column), lines[d.loc.line - 1] + 1)
        << format_diagnostic(d);
  }
  EXPECT_TRUE(located) << path << ": no error names a line and column\n" << test::dump(diag);
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string s = std::filesystem::path(info.param).stem().string();
  std::replace_if(
      s.begin(), s.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  return s;
}

INSTANTIATE_TEST_SUITE_P(Files, BadCorpus, ::testing::ValuesIn(bad_files()), test_name);

TEST(BadCorpus, HasManyFiles) {
  EXPECT_GE(bad_files().size(), 80u);
}

}  // namespace
}  // namespace cmasim
