# swarm-arena-v1: raw Bullet vs the full cmasim loop on the same scene.
add_library(swarm_scene STATIC swarm_scene.cpp)
target_link_libraries(swarm_scene PUBLIC cmasim_recording)
cmasim_defaults(swarm_scene)

# The raw-Bullet baseline: the one program outside engine/ that includes Bullet, on purpose:
# it is the yardstick the engine's overhead is measured against.
add_executable(swarm_raw_bullet raw_bullet.cpp)
target_link_libraries(swarm_raw_bullet PRIVATE swarm_scene PkgConfig::BULLET)
cmasim_defaults(swarm_raw_bullet)

add_executable(swarm_cmasim cmasim_loop.cpp)
target_link_libraries(swarm_cmasim PRIVATE swarm_scene)
cmasim_defaults(swarm_cmasim)
target_compile_definitions(swarm_scene PRIVATE CMASIM_BENCH_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
