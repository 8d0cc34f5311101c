# caster_bench: CPU depth casts per frame of a Kinect V1 (camera 640x480 and projector 768x480),
# on the default world and on the paper's field; p50/p95 per cast and per frame (caster_bench.cpp).
# It shares the render tests' scene helpers (initial states), which need nothing but the spec.
add_executable(caster_bench caster_bench.cpp ${PROJECT_SOURCE_DIR}/tests/render/test_scenes.cpp)
target_include_directories(caster_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/render)
target_compile_definitions(caster_bench PRIVATE CMASIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(caster_bench PRIVATE cmasim_depth_caster benchmark::benchmark_main)
cmasim_defaults(caster_bench)
