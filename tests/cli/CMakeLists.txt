# Tests of the installed and documented command line.
if(TARGET cmasim)
  # cmake --install into a temporary prefix; the binary and programs built against the package
  # run with the source and build trees hidden (needs root for the private mount namespace).
  add_test(NAME cli.installed_binary_runs_alone
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.installed_binary_runs_alone PROPERTIES TIMEOUT 600)
endif()
