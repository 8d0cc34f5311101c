# perception_tests: the simulated Kinect, the blob pipeline, tracking, Fig. 12 on a coarse grid,
# the perceived room in closed loop, and the tick's allocations with a sensor (the replaced
# operator new of tests/common counts only inside the allocation tests' windows).
cmasim_add_test(perception_tests
  SOURCES kinect_test.cpp noise_test.cpp blob_test.cpp tracker_test.cpp figure12_test.cpp
          world_test.cpp alloc_test.cpp depth_png_test.cpp ${CMASIM_ALLOCATION_HOOK}
  LIBS cmasim_perception_figures cmasim_recording cmasim_opencv)
