cmasim_add_test(engine_tests
  SOURCES physics_test.cpp impact_test.cpp mixer_test.cpp proximity_test.cpp quad_flight_test.cpp
          run_output_test.cpp
          shipped_worlds_test.cpp test_worlds.cpp
  LIBS cmasim_recording cmasim_engine nlohmann_json::nlohmann_json)
# The physics tests reach the engine's private BulletWorld (no Bullet types in its header), the
# proximity test the recording library's private metrics.
target_include_directories(engine_tests PRIVATE ${PROJECT_SOURCE_DIR}/engine/src
                                                ${PROJECT_SOURCE_DIR}/recording/src)
# Replaces the global operator new to count allocations: its own executable.
cmasim_add_test(engine_alloc_tests SOURCES alloc_test.cpp test_worlds.cpp ${CMASIM_ALLOCATION_HOOK}
                LIBS cmasim_recording)
