// Every file in tests/data/bad/ must fail to load with the error its first line announces:
//   # expect: [FILE:]LINE:COL: substring
// FILE (the base name of the file the error is in) defaults to the world file itself; COL may
// be `*` for parser errors whose column is yaml-cpp's business.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>

#include "test_util.hpp"

namespace cmasim {
namespace {

struct Expectation {
  std::string file;  // base name, empty = the world file
  int line = 0;
  int column = -1;  // -1 = any
  std::string text;
};

std::optional<Expectation> parse_expectation(const std::string& first_line) {
  static const std::regex re(R"(^# expect: (?:([^:]+):)?(\d+):(\d+|\*): (.*)$)");
  std::smatch m;
  if (!std::regex_match(first_line, m, re)) return std::nullopt;
  Expectation e;
  e.file = m[1].str();
  e.line = std::stoi(m[2].str());
  e.column = m[3].str() == "*" ? -1 : std::stoi(m[3].str());
  e.text = m[4].str();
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

class BadCorpus : public ::testing::TestWithParam<std::string> {};

TEST_P(BadCorpus, FailsWithTheAnnouncedError) {
  const std::string path = GetParam();
  std::ifstream in(path, std::ios::binary);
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
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string s = std::filesystem::path(info.param).stem().string();
  std::replace_if(
      s.begin(), s.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  return s;
}

INSTANTIATE_TEST_SUITE_P(Files, BadCorpus, ::testing::ValuesIn(bad_files()), test_name);

TEST(BadCorpus, HasManyFiles) {
  EXPECT_GE(bad_files().size(), 60u);
}

}  // namespace
}  // namespace cmasim
