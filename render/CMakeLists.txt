# cmasim_render: off-screen rendering (OSMesa, llvmpipe) of a read-only WorldSpec + SimState,
# PNG output, frame/video recording and the top-down paths plot. It never steps anything: it
# links the spec library (and outdir, the output folder), never the engine (checked by
# cmake/Layers.cmake).
file(GLOB_RECURSE CMASIM_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cmasim_render STATIC ${CMASIM_RENDER_SOURCES})
target_include_directories(cmasim_render PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Cairo draws the 2D pictures (charts, paths plot, frame overlays) anti-aliased, with a real font.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
target_link_libraries(cmasim_render PUBLIC cmasim_spec cmasim_outdir
                                    PRIVATE PkgConfig::OSMESA PNG::PNG PkgConfig::CAIRO)
# libOSMesa exports the gl* entry points itself; no libGL, no loader.
target_compile_definitions(cmasim_render PRIVATE GL_GLEXT_PROTOTYPES)
cmasim_defaults(cmasim_render)
cmasim_install_library(cmasim_render render)
