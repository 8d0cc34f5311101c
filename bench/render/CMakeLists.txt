# render_bench: frames per second of the default world at 640x480 (see render_bench.cpp).
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE cmasim_render benchmark::benchmark_main)
target_compile_definitions(render_bench PRIVATE CMASIM_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
cmasim_defaults(render_bench)
