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

# The merge's shard files (sweep/src/shard_file.cpp) and the tables of their records, seeded by
# tools/fuzz.sh with tests/fuzz/shard_seeds/ (real shard files of small sweeps). The sweep
# library needs the renderer, which this build leaves out: the target compiles the three
# sources it fuzzes itself (sweep.png's drawing is a stub in the target).
add_executable(shard_merge_fuzz shard_merge_fuzz.cpp ${PROJECT_SOURCE_DIR}/sweep/src/shard_file.cpp
                                ${PROJECT_SOURCE_DIR}/sweep/src/cell_id.cpp
                                ${PROJECT_SOURCE_DIR}/sweep/src/tables.cpp)
target_link_libraries(shard_merge_fuzz PRIVATE cmasim_spec cmasim_outdir
                                               nlohmann_json::nlohmann_json OpenSSL::Crypto)
target_include_directories(shard_merge_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/sweep/src)
target_link_options(shard_merge_fuzz PRIVATE -fsanitize=fuzzer)
cmasim_defaults(shard_merge_fuzz)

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
