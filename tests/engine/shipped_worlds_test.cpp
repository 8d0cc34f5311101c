// Every world shipped in worlds/ loads and runs (its first 2 s, without diverging).
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "cmasim/engine/simulation.hpp"
#include "cmasim/spec/world_loader.hpp"

namespace cmasim {
namespace {

std::vector<std::string> shipped_worlds() {
  std::vector<std::string> files;
  for (const auto& e :
       std::filesystem::recursive_directory_iterator(std::string(CMASIM_SOURCE_DIR) + "/worlds"))
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

class ShippedWorld : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedWorld, LoadsAndRuns) {
  Diagnostics diag;
  LoadOptions options;
  options.duration = 2.0;
  auto spec = load_world_file(GetParam(), options, diag);
  std::ostringstream os;
  diag.print(os);
  ASSERT_TRUE(spec) << os.str();
  Simulation sim(*spec);
  StepStatus status = StepStatus::Running;
  while (status == StepStatus::Running) status = sim.step();
  EXPECT_EQ(status, StepStatus::Finished) << sim.failure();
}

INSTANTIATE_TEST_SUITE_P(Worlds, ShippedWorld, ::testing::ValuesIn(shipped_worlds()),
                         [](const auto& info) {
                           std::string name = std::filesystem::path(info.param).stem().string();
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
}  // namespace cmasim
