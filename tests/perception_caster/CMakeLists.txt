# The CPU depth caster (issue 12): closed forms, frames and allocations, and (with the renderer)
# a pixel-by-pixel cross-check against the OSMesa depth buffer.
# Its tests are named Caster*, Pinhole.* (ctest -R "Caster|Pinhole").
set(PERCEPTION_CASTER_SOURCES
  pinhole_test.cpp caster_shapes_test.cpp caster_frames_test.cpp caster_checks.cpp reference.cpp
  ${PROJECT_SOURCE_DIR}/tests/render/test_scenes.cpp ${CMASIM_ALLOCATION_HOOK})
set(PERCEPTION_CASTER_LIBS cmasim_depth_caster)
if(TARGET cmasim_render)
  list(APPEND PERCEPTION_CASTER_SOURCES caster_vs_renderer_test.cpp)
  list(APPEND PERCEPTION_CASTER_LIBS cmasim_render)
endif()
cmasim_add_test(perception_caster_tests SOURCES ${PERCEPTION_CASTER_SOURCES}
                LIBS ${PERCEPTION_CASTER_LIBS})
target_include_directories(perception_caster_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/render)
