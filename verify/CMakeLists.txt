# cmasim_verify: the paper's numerical verification, kept out of the runtime planner library:
# the static 2D grid planners (A*, Theta*, visibility graph), the Moving AI readers, and the
# verification protocol and statistics. Eigen and the planner library only (and threads, which
# run Moving AI scenarios side by side).
file(GLOB_RECURSE CMASIM_VERIFY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cmasim_verify STATIC ${CMASIM_VERIFY_SOURCES})
target_include_directories(cmasim_verify PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
find_package(Threads REQUIRED)
target_link_libraries(cmasim_verify PUBLIC cmasim_planner Eigen3::Eigen PRIVATE Threads::Threads)
cmasim_defaults(cmasim_verify)
cmasim_install_library(cmasim_verify verify)
