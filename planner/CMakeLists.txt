# cmasim_planner: path planners. Depends on Eigen alone; obstacles and neighbours arrive as plain
# data (include/cmasim/planner/types.hpp).
file(GLOB_RECURSE CMASIM_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cmasim_planner STATIC ${CMASIM_PLANNER_SOURCES})
target_include_directories(cmasim_planner PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cmasim_planner PUBLIC Eigen3::Eigen)
cmasim_defaults(cmasim_planner)
cmasim_install_library(cmasim_planner planner)
