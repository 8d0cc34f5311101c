cmasim_add_test(planner_tests
  SOURCES straight_planner_test.cpp config_test.cpp cma_terms_test.cpp cma_smoothing_test.cpp
          spatial_hash_test.cpp kinematic_test.cpp astar_intervals_test.cpp
  LIBS cmasim_planner)
# Replaces the global operator new to count allocations: its own executable.
cmasim_add_test(planner_alloc_tests SOURCES alloc_test.cpp ${CMASIM_ALLOCATION_HOOK}
                LIBS cmasim_planner)
