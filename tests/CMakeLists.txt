# Tests, one GoogleTest executable per area. Each area's folder has its own CMakeLists.txt.
include(GoogleTest)

# cmasim_add_test(name SOURCES... LIBS...): a GoogleTest executable whose tests CTest runs one by one.
# The replaced operator new that allocation-watching tests share (tests/common).
set(CMASIM_ALLOCATION_HOOK ${CMAKE_CURRENT_SOURCE_DIR}/common/allocation_hook.cpp)

function(cmasim_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE CMASIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  cmasim_defaults(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 300)
endfunction()

# Every area by default; CMASIM_TEST_ONLY limits the build to some (e.g. -DCMASIM_TEST_ONLY=engine).
# (A cached list of all areas would keep a build folder from picking up an area added later.)
set(CMASIM_TEST_ONLY "" CACHE STRING "Test areas to build (a ;-list; empty: every area)")
set(areas planner engine loader render perception verify cli stress export sweep perception_caster
          outdir)
if(CMASIM_TEST_ONLY)
  set(areas ${CMASIM_TEST_ONLY})
endif()
foreach(area IN LISTS areas)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# The Python module's tests go with the module (CMASIM_BUILD_PYTHON), whatever the areas.
if(CMASIM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
