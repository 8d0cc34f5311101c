# cmasim_depth_caster: the CPU depth caster (issue 12). Z-depth images of a WorldSpec + SimState
# through a pinhole camera, by ray casting the analytic shapes and rasterising meshes
# (cmasim/perception/depth_caster.hpp). It reads snapshots like render/, but needs no OpenGL: it
# links the spec library alone (checked below). Included from perception/CMakeLists.txt.
add_library(cmasim_depth_caster STATIC
  src/arena_depth.cpp src/convex_shapes.cpp src/depth_caster.cpp src/mesh_raster.cpp
  src/screen_rect.cpp)
target_include_directories(cmasim_depth_caster
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cmasim_depth_caster PUBLIC cmasim_spec)
cmasim_defaults(cmasim_depth_caster)
# The pixel loops are written branch-free for the vectoriser: -fno-trapping-math lets it turn
# their selects and min/max into vector code (nothing here reads floating-point exception
# flags), and the dynamic cost model lets -O2 (RelWithDebInfo, the default build) vectorise
# loops of any length as -O3 does. Results are bit-identical either way.
target_compile_options(cmasim_depth_caster PRIVATE -fno-trapping-math -fvect-cost-model=dynamic)
cmasim_install_library(cmasim_depth_caster depth_caster)
cmasim_forbid_links(cmasim_depth_caster cmasim_render cmasim_engine cmasim_recording
                    PkgConfig::OSMESA PkgConfig::BULLET)
