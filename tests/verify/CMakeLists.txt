# verify_tests: the static 2D planners, the Moving AI readers, the verification protocol and
# its PNG output (cli/verify_plot.cpp is compiled in, it has no CLI11 dependency).
cmasim_add_test(verify_tests
  SOURCES grid_search_test.cpp movingai_test.cpp protocol_test.cpp verify_plot_test.cpp
          ${PROJECT_SOURCE_DIR}/cli/verify_plot.cpp
  LIBS cmasim_planner PNG::PNG)
target_include_directories(verify_tests PRIVATE ${PROJECT_SOURCE_DIR}/cli)

# Writes tests/data/movingai/*.map and *.scen (lengths from the independent Dijkstra). Not a
# test: run it by hand when the generated data should change.
add_executable(movingai_gen movingai_gen.cpp)
target_link_libraries(movingai_gen PRIVATE cmasim_planner)
cmasim_defaults(movingai_gen)
