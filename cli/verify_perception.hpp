#pragma once
// `cmasim verify --figure11 / --figure12`: the paper's practical validation and its sensor's
// area error, reproduced with the simulated Kinect (docs/perception.md). Kept apart from the
// rest of verify_command.cpp; it registers its flags and runs when one is given.
#include <string>

namespace CLI {
class App;
}
namespace cmasim::planner::verify {
struct ProtocolOptions;
}

namespace cmasim::cli {

struct PerceptionFigureArgs {
  bool figure11 = false;
  bool figure12 = false;
};

void add_perception_figure_flags(CLI::App* cmd, PerceptionFigureArgs& args);
// Runs the requested figure into `out`; false if neither flag was given. Sets exit_code.
bool run_perception_figures(const PerceptionFigureArgs& args, const std::string& out,
                            const planner::verify::ProtocolOptions& protocol, bool check,
                            int& exit_code);

}  // namespace cmasim::cli
