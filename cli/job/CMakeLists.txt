# cmasim_run_job: what `cmasim run` does with a loaded world (outputs, exports, frames), shared
# by the executable and the Python module.
add_library(cmasim_run_job STATIC run_job.cpp output_estimate.cpp output_guard.cpp)
target_include_directories(cmasim_run_job PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cmasim_run_job PUBLIC cmasim_recording cmasim_spec cmasim_outdir
                                     PRIVATE cmasim_export cmasim_render cmasim_perception)
cmasim_defaults(cmasim_run_job)
