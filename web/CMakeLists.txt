# cmasim_web: the replay page of `cmasim view`. The page template (web/replay/*, with three.js
# from the npm package pinned in web/package-lock.json) is assembled by node at build time into
# a C++ source and compiled in; `make` installs the npm packages first (npm ci).
find_program(CMASIM_NODE node REQUIRED)
set(CMASIM_THREE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/three)
if(NOT EXISTS ${CMASIM_THREE_DIR}/build/three.module.js)
  message(FATAL_ERROR "three.js is not installed: run `make web-deps` (npm ci in web/)")
endif()
set(CMASIM_PAGE_CPP ${CMAKE_CURRENT_BINARY_DIR}/replay_template.cpp)
set(CMASIM_PAGE_HTML ${CMAKE_CURRENT_BINARY_DIR}/replay_template.html)
file(GLOB CMASIM_PAGE_INPUTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/replay/*
     ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.js)
add_custom_command(
  OUTPUT ${CMASIM_PAGE_CPP} ${CMASIM_PAGE_HTML}
  COMMAND ${CMASIM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/build-page.js ${CMASIM_PAGE_CPP}
          ${CMASIM_PAGE_HTML}
  DEPENDS ${CMASIM_PAGE_INPUTS} ${CMASIM_THREE_DIR}/build/three.module.js
          ${CMASIM_THREE_DIR}/build/three.core.js ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "Building the replay page template (three.js inlined)"
  VERBATIM)
file(GLOB CMASIM_WEB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cmasim_web STATIC ${CMASIM_WEB_SOURCES} ${CMASIM_PAGE_CPP})
target_include_directories(cmasim_web PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cmasim_web PUBLIC cmasim_recording PRIVATE cmasim_export nlohmann_json::nlohmann_json)
cmasim_defaults(cmasim_web)
