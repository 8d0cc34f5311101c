# cmasim_stress: randomized collision campaigns (generator, invariant checker, reports).
# Talks to the engine through its public headers only.
file(GLOB CMASIM_STRESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cmasim_stress STATIC ${CMASIM_STRESS_SOURCES})
target_include_directories(cmasim_stress PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cmasim_stress PUBLIC cmasim_recording cmasim_engine nlohmann_json::nlohmann_json)
cmasim_defaults(cmasim_stress)
