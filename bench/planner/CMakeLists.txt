# planner_bench: one planner tick at N = 100, 1000, 10000 drones. Measure in Release.
add_executable(planner_bench planner_bench.cpp)
target_link_libraries(planner_bench PRIVATE cmasim_planner benchmark::benchmark_main)
cmasim_defaults(planner_bench)
