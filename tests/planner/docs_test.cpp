// docs/world-format.md's planner table is generated from planner_params(): every key the loader
// accepts is documented, with its real bounds, defaults and meaning.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "param_table.hpp"

namespace cmasim::planner {
namespace {

constexpr const char* kBegin = "<!-- planner-table: generated from planner_params() -->\n";
constexpr const char* kEnd = "<!-- end planner-table -->";

std::string world_format_md() {
  std::ifstream in(std::string(CMASIM_SOURCE_DIR) + "/docs/world-format.md");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Docs, PlannerTableIsGeneratedFromTheParameterTable) {
  const std::string md = world_format_md();
  const auto begin = md.find(kBegin);
  ASSERT_NE(begin, std::string::npos) << "docs/world-format.md lacks the marker " << kBegin;
  const auto start = begin + std::string(kBegin).size();
  const auto end = md.find(kEnd, start);
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(md.substr(start, end - start), planner_param_table())
      << "docs/world-format.md's planner table is out of date: run tools/update-docs.sh";
}

TEST(Docs, EveryAcceptedPlannerKeyHasADocumentedRow) {
  const std::string md = world_format_md();
  for (const ParamDesc& p : planner_params()) {
    EXPECT_NE(md.find("| `" + std::string(p.key) + "` |"), std::string::npos) << p.key;
    EXPECT_FALSE(p.doc.empty()) << p.key;
  }
}

}  // namespace
}  // namespace cmasim::planner
