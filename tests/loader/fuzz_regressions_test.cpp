// Inputs the fuzzer (tests/fuzz) found to crash, hang or misbehave, kept as regressions. They
// are loaded the way the fuzz target loads them and must obey its rules: a world and no error,
// or no world and a located error. ctest's timeout catches a hang; each took seconds or more
// before its fix and takes well under one now.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "test_util.hpp"

namespace cmasim {
namespace {

std::vector<std::string> regression_files() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(test::data_path("fuzz-regressions")))
    if (entry.is_regular_file() && entry.path().extension() != ".md")
      files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

class FuzzRegression : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzRegression, LoadsOrFailsWithALocatedError) {
  std::ifstream in(GetParam(), std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  Diagnostics diag;
  const auto world = load_world_text(text.str(), "fuzz.yaml",
                                     std::string(CMASIM_SOURCE_DIR) + "/worlds", {}, diag);
  EXPECT_EQ(world == nullptr, diag.has_errors()) << test::dump(diag);
  if (world) return;
  bool located = false;
  for (const Diagnostic& d : diag.all())
    located = located || (d.severity == Severity::Error && d.loc.line >= 1 && d.loc.column >= 1);
  EXPECT_TRUE(located) << test::dump(diag);
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string s = std::filesystem::path(info.param).stem().string();
  std::replace_if(
      s.begin(), s.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  return s;
}

INSTANTIATE_TEST_SUITE_P(Files, FuzzRegression, ::testing::ValuesIn(regression_files()), test_name);

}  // namespace
}  // namespace cmasim
