# The CPU depth caster (issue 12): closed forms, frames and allocations, and (with the renderer)
# a pixel-by-pixel cross-check against the OSMesa depth buffer.
# Its tests are named Caster*, Pinhole.* (ctest -R "Caster|Pinhole").
cmasim_add_test(perception_caster_tests
                SOURCES pinhole_test.cpp caster_shapes_test.cpp caster_frames_test.cpp
                        caster_checks.cpp reference.cpp ${PROJECT_SOURCE_DIR}/tests/render/test_scenes.cpp
                        ${CMASIM_ALLOCATION_HOOK}
                LIBS cmasim_depth_caster)
target_include_directories(perception_caster_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/render)
# The cross-check against OSMesa is its own executable, without the replaced operator new of the
# allocation tests: Mesa's LLVM, loaded into the process, frees some of what that operator new
# hands it with free(), which AddressSanitizer reports as an alloc-dealloc mismatch.
if(TARGET cmasim_render)
  cmasim_add_test(perception_caster_gl_tests
                  SOURCES caster_vs_renderer_test.cpp caster_checks.cpp reference.cpp
                          ${PROJECT_SOURCE_DIR}/tests/render/test_scenes.cpp
                  LIBS cmasim_depth_caster cmasim_render)
  target_include_directories(perception_caster_gl_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/render)
endif()
