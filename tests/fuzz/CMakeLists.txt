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
