# cmasim: the command-line executable. CLI11 is expensive to compile (~5 s per file), so only
# the files here include it.
add_subdirectory(job)
file(GLOB CMASIM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(cmasim ${CMASIM_CLI_SOURCES})
target_link_libraries(cmasim PRIVATE cmasim_run_job cmasim_recording cmasim_engine cmasim_stress cmasim_sweep cmasim_batch cmasim_render cmasim_export cmasim_web cmasim_verify cmasim_perception_figures cmasim_planner CLI11::CLI11
                                     nlohmann_json::nlohmann_json)
cmasim_defaults(cmasim)
