# perception/: simulated depth sensors (issue 12).
include(${CMAKE_CURRENT_SOURCE_DIR}/DepthCaster.cmake)
