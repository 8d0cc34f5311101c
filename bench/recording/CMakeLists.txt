# fixed_format_bench: one CSV field, the recorder's exact formatter against std::to_chars and
# snprintf (docs/output.md: every field is what printf("%.*f") writes). Measure in Release.
add_executable(fixed_format_bench fixed_format_bench.cpp)
target_link_libraries(fixed_format_bench PRIVATE cmasim_spec benchmark::benchmark_main)
# The formatter is the recording library's private header.
target_include_directories(fixed_format_bench PRIVATE ${PROJECT_SOURCE_DIR}/recording/src)
cmasim_defaults(fixed_format_bench)
