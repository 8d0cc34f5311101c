// Prints the planner-key table of docs/world-format.md (tools/update-docs.sh puts it there).
#include <iostream>

#include "param_table.hpp"

int main() {
  std::cout << cmasim::planner::planner_param_table();
  return 0;
}
