# The export formats (export/, web/): C++ checks, the independent MCAP reader (node), the page's
# JavaScript unit tests, and the replay page in a real browser (chromium, headless).
cmasim_add_test(export_tests SOURCES export_test.cpp replay_input_test.cpp
                LIBS cmasim_export cmasim_web cmasim_recording nlohmann_json::nlohmann_json)
# replay_input_test.cpp tests the page's readers, which are internal to the web library.
target_include_directories(export_tests PRIVATE ${PROJECT_SOURCE_DIR}/web/src)
find_program(CMASIM_NODE_FOR_TESTS node)
if(CMASIM_NODE_FOR_TESTS)
  add_test(NAME mcap_independent_reader
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mcap_reader_test.sh $<TARGET_FILE:cmasim>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mcap_runs)
  set_tests_properties(mcap_independent_reader PROPERTIES TIMEOUT 300
                       ENVIRONMENT GALLIUM_DRIVER=llvmpipe)
  add_test(NAME web_unit_tests COMMAND ${CMASIM_NODE_FOR_TESTS} --test
           ${PROJECT_SOURCE_DIR}/web/test/json_schema.test.js
           ${PROJECT_SOURCE_DIR}/web/test/schemas_pinned.test.js)
  # Skipped (exit 77) where chromium is not installed.
  add_test(NAME replay_page_in_chromium
           COMMAND ${CMASIM_NODE_FOR_TESTS} ${PROJECT_SOURCE_DIR}/web/test/replay_browser.js
                   $<TARGET_FILE:cmasim> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/replay_run)
  set_tests_properties(replay_page_in_chromium PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()
