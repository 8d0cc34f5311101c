# cmasim_sweep: `cmasim sweep SPEC.yaml`: worlds x parameter grid x seeds, each run in its own
# child process and directory, with resume, shards, merge and the tidy table, report and plots.
# It checks every cell's world with the engine's own loader (on the world's YAML tree with the
# spec's values put in) and draws with render/'s chart code.
file(GLOB CMASIM_SWEEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cmasim_sweep STATIC ${CMASIM_SWEEP_SOURCES})
target_include_directories(cmasim_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cmasim_sweep PUBLIC cmasim_recording cmasim_engine cmasim_batch
                                   PRIVATE cmasim_render cmasim_export yaml-cpp nlohmann_json::nlohmann_json
                                           OpenSSL::Crypto)
cmasim_defaults(cmasim_sweep)
# GCC 12 reports a false dangling-pointer warning inside yaml-cpp 0.7's inline node code.
set_source_files_properties(${CMASIM_SWEEP_SOURCES} PROPERTIES COMPILE_OPTIONS -Wno-dangling-pointer)
