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

# What `cmasim view` reads: scene.json's schema and the CSV readers (docs/fuzzing.md). The web
# library needs node and the renderer, which the fuzz build leaves out: its reader sources
# (standard library and nlohmann-json only) are compiled into the target instead.
add_executable(scene_json_fuzz scene_json_fuzz.cpp
  ${PROJECT_SOURCE_DIR}/web/src/byte_reader.cpp ${PROJECT_SOURCE_DIR}/web/src/csv_reader.cpp
  ${PROJECT_SOURCE_DIR}/web/src/scene_json.cpp ${PROJECT_SOURCE_DIR}/web/src/recorded_tracks.cpp)
target_include_directories(scene_json_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/web/src)
target_link_libraries(scene_json_fuzz PRIVATE nlohmann_json::nlohmann_json)
target_link_options(scene_json_fuzz PRIVATE -fsanitize=fuzzer)
cmasim_defaults(scene_json_fuzz)
