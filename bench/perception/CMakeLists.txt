# perception_bench: the per-frame cost of the simulated Kinect and the blob pipeline, and the
# real-time factor of the default world with one 30 Hz sensor (targets: docs/perception.md).
add_executable(perception_bench perception_bench.cpp)
target_link_libraries(perception_bench PRIVATE cmasim_perception cmasim_recording)
target_compile_definitions(perception_bench PRIVATE CMASIM_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
cmasim_defaults(perception_bench)
