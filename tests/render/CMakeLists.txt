cmasim_add_test(render_tests
  SOURCES camera_test.cpp depth_test.cpp golden_test.cpp png_test.cpp paths_plot_test.cpp
          frame_recorder_test.cpp trails_test.cpp test_scenes.cpp render_is_read_only_test.cpp
  LIBS cmasim_render cmasim_recording)

# The built render library refers to nothing of the engine (cmake/Layers.cmake checks the links).
add_test(NAME render.never_steps
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIB=$<TARGET_FILE:cmasim_render>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/render_never_steps.cmake)
