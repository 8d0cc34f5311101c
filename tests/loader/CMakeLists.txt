cmasim_add_test(loader_tests
  SOURCES good_world_test.cpp bad_corpus_test.cpp diagnostics_test.cpp random_placement_test.cpp
          planner_keys_test.cpp model_test.cpp shipped_worlds_test.cpp
          spawn_checks_test.cpp
  LIBS cmasim_engine yaml-cpp)
