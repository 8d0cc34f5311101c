cmasim_add_test(loader_tests
  SOURCES good_world_test.cpp bad_corpus_test.cpp diagnostics_test.cpp random_placement_test.cpp
          planner_keys_test.cpp model_test.cpp shipped_worlds_test.cpp
          spawn_checks_test.cpp sphere_grid_test.cpp run_size_test.cpp fuzz_regressions_test.cpp
          shape_geometry_test.cpp
          alias_test.cpp text_check_test.cpp ${CMASIM_ALLOCATION_HOOK}
  LIBS cmasim_spec yaml-cpp)
# The grid and size tests reach into the loader's internal headers.
target_include_directories(loader_tests PRIVATE ${PROJECT_SOURCE_DIR}/spec/src)

# Every bad world through the real executable: exit code 2 and a file:line:col: error: line
# from both `cmasim validate` and `cmasim run`, and nothing written by `run`.
if(TARGET cmasim)
  add_test(NAME loader.bad_corpus_cli
           COMMAND ${CMAKE_COMMAND} -DCMASIM=$<TARGET_FILE:cmasim>
                   -DBAD_DIR=${PROJECT_SOURCE_DIR}/tests/data/bad
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/bad_corpus_cli
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/bad_corpus_cli.cmake)
  set_tests_properties(loader.bad_corpus_cli PROPERTIES TIMEOUT 300)
endif()
