# cmasim_engine: the Simulation that steps a SimState: the tick loop, dynamics (Bullet) and the
# cascaded controller. Bullet is a PRIVATE dependency: no bt* type appears in a public header.
file(GLOB_RECURSE CMASIM_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cmasim_engine STATIC ${CMASIM_ENGINE_SOURCES})
target_include_directories(cmasim_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cmasim_engine
  PUBLIC cmasim_spec cmasim_planner Eigen3::Eigen
  PRIVATE PkgConfig::BULLET)
cmasim_defaults(cmasim_engine)
