# cmasim_batch: running cmasim's campaigns elsewhere: child processes spawned with an argv
# (never a shell), Slurm job arrays (sbatch, squeue) and GNU parallel, shard indices from the
# environment. It knows nothing of worlds: `cmasim sweep` and `cmasim stress` describe their
# shards to it.
file(GLOB CMASIM_BATCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cmasim_batch STATIC ${CMASIM_BATCH_SOURCES})
target_include_directories(cmasim_batch PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cmasim_batch PUBLIC Threads::Threads PRIVATE cmasim_outdir)
cmasim_defaults(cmasim_batch)
cmasim_install_library(cmasim_batch batch)
