cmasim_add_test(render_tests
  SOURCES camera_test.cpp depth_test.cpp golden_test.cpp png_test.cpp paths_plot_test.cpp
          frame_recorder_test.cpp trails_test.cpp test_scenes.cpp render_is_read_only_test.cpp
  LIBS cmasim_render)
