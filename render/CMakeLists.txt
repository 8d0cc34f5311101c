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
                                    PRIVATE PNG::PNG PkgConfig::CAIRO ${CMAKE_DL_LIBS})
# libOSMesa is loaded at the first render (src/gl_api.cpp), not linked: linking it loads LLVM
# into every process (about 50 ms). Only its headers are used at build time, and its soname.
target_include_directories(cmasim_render SYSTEM PRIVATE ${OSMESA_INCLUDE_DIRS})
find_library(CMASIM_OSMESA_LIBRARY NAMES OSMesa HINTS ${OSMESA_LIBRARY_DIRS} REQUIRED)
file(REAL_PATH "${CMASIM_OSMESA_LIBRARY}" CMASIM_OSMESA_REAL)
if(NOT CMASIM_OSMESA_REAL MATCHES "(libOSMesa\\.so\\.[0-9]+)")
  message(FATAL_ERROR "cannot tell libOSMesa's soname from ${CMASIM_OSMESA_REAL}")
endif()
target_compile_definitions(cmasim_render PRIVATE CMASIM_OSMESA_SONAME="${CMAKE_MATCH_1}")
cmasim_defaults(cmasim_render)
cmasim_install_library(cmasim_render render)
