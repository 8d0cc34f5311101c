# cmasim_export: other tools' formats of a run. MCAP (Foxglove, Lichtblick) with libzstd and
# liblz4 for its chunks, TUM trajectories (evo). Both are RecordSinks: they run on the recorder's
# writer thread. The replay page (web/) is built by cli/view_command.cpp from the CSV files.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(ZLIB REQUIRED)
file(GLOB CMASIM_EXPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cmasim_export STATIC ${CMASIM_EXPORT_SOURCES})
target_include_directories(cmasim_export PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cmasim_export PUBLIC cmasim_recording
                                    PRIVATE cmasim_render nlohmann_json::nlohmann_json PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB)
cmasim_defaults(cmasim_export)
