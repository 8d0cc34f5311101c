# Benchmarks. Performance targets are checked here (make bench), never in unit tests.
add_subdirectory(swarm)
foreach(area planner recording render perception perception_caster)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
