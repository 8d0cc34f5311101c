# libFuzzer targets (clang only; configured by tools/fuzz.sh with -DCMASIM_FUZZ=ON).
# The compile flags for our code come from the top-level CMakeLists.txt.
add_executable(world_loader_fuzz world_loader_fuzz.cpp)
target_link_libraries(world_loader_fuzz PRIVATE cmasim_spec)
target_link_options(world_loader_fuzz PRIVATE -fsanitize=fuzzer)
# Relative paths in fuzzed worlds (meshes, model files) resolve against the shipped worlds.
target_compile_definitions(world_loader_fuzz PRIVATE
  CMASIM_FUZZ_BASE_DIR="${PROJECT_SOURCE_DIR}/worlds")
cmasim_defaults(world_loader_fuzz)

# The mesh loader (header bounds, then assimp), seeded by tools/fuzz.sh with OBJ, STL, PLY and
# DAE files, each prefixed by its format byte. It reaches into the loader's internal header.
add_executable(mesh_loader_fuzz mesh_loader_fuzz.cpp)
target_link_libraries(mesh_loader_fuzz PRIVATE cmasim_spec)
target_include_directories(mesh_loader_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/spec/src)
target_link_options(mesh_loader_fuzz PRIVATE -fsanitize=fuzzer)
cmasim_defaults(mesh_loader_fuzz)

# The sweep spec (cmasim sweep SPEC.yaml). The sweep library also draws (render/) and runs
# (engine, recording), which the fuzz build leaves out: the target compiles the spec's own
# sources, which need only the world loader.
add_executable(sweep_spec_fuzz sweep_spec_fuzz.cpp ${PROJECT_SOURCE_DIR}/sweep/src/spec.cpp
                               ${PROJECT_SOURCE_DIR}/sweep/src/executable_identity.cpp)
target_include_directories(sweep_spec_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/sweep/include
                                                   ${PROJECT_SOURCE_DIR}/sweep/src)
target_link_libraries(sweep_spec_fuzz PRIVATE cmasim_spec yaml-cpp OpenSSL::Crypto)
target_link_options(sweep_spec_fuzz PRIVATE -fsanitize=fuzzer)
target_compile_definitions(sweep_spec_fuzz PRIVATE
  CMASIM_FUZZ_TINY_WORLD="${PROJECT_SOURCE_DIR}/tests/sweep/data/tiny.yaml"
  CMASIM_FUZZ_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
cmasim_defaults(sweep_spec_fuzz)
