# cmasim_recording: runs that record. run_world steps a Simulation to its end and streams
# trajectory.csv, obstacles.csv and events.csv (on a writer thread), the proximity metrics and
# summary.json; atomic whole-file writes.
file(GLOB_RECURSE CMASIM_RECORDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cmasim_recording STATIC ${CMASIM_RECORDING_SOURCES})
target_include_directories(cmasim_recording PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cmasim_recording
  PUBLIC cmasim_engine cmasim_spec cmasim_outdir
  PRIVATE nlohmann_json::nlohmann_json OpenSSL::Crypto Threads::Threads)
cmasim_defaults(cmasim_recording)
cmasim_install_library(cmasim_recording recording)
