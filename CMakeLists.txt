cmake_minimum_required(VERSION 3.25)
project(cmasim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(CMASIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CMASIM_BUILD_TESTS "Build the tests" ON)
option(CMASIM_BUILD_BENCH "Build the benchmarks" ON)
option(CMASIM_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(CMASIM_BUILD_RENDER "Build the renderer and the cmasim executable (needs OSMesa)" ON)
option(CMASIM_BUILD_PYTHON "Build the Python module (needs pybind11-dev, python3-numpy, render)" ON)
if(CMASIM_BUILD_PYTHON AND NOT CMASIM_BUILD_RENDER)
  set(CMASIM_BUILD_PYTHON OFF)
endif()
# The Python module is a shared object that links the static libraries: they are compiled as
# position-independent code (results are the same; only addressing changes).
if(CMASIM_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CompilerSettings)
include(Dependencies)
include(Layers)
include(Install)

# The fuzz build instruments our own code for libFuzzer, ASan and UBSan; the system libraries
# (Bullet, assimp, yaml-cpp) stay as Debian built them. See docs/fuzzing.md.
if(CMASIM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -Wno-unknown-warning-option)
  add_link_options(-fsanitize=address,undefined)
endif()

# Each top-level folder is its own target, so the build enforces the boundaries (checked at the
# end, cmake/Layers.cmake): planner (Eigen only) <- verify; planner <- spec (WorldSpec, SimState,
# loader) <- render; spec <- engine (the only Bullet user) <- recording <- stress <- cli;
# python (the cmasim module) beside cli; outdir (the output folder, POSIX only) under spec,
# render and recording; spec <- perception (depth sensors, blobs, OpenCV inside) <- run_job.
add_subdirectory(outdir)
add_subdirectory(planner)
add_subdirectory(verify)
add_subdirectory(spec)
add_subdirectory(engine)
add_subdirectory(recording)
add_subdirectory(stress)
add_subdirectory(batch)
if(CMASIM_BUILD_RENDER)
  # perception does not use render; it is built with the parts that use it (cli, python), so a
  # loader-only build (the fuzz targets) needs neither OpenCV nor libpng.
  add_subdirectory(perception)
  add_subdirectory(render)
  add_subdirectory(export)
  add_subdirectory(web)
  add_subdirectory(sweep)
  add_subdirectory(cli)
endif()
if(CMASIM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(CMASIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CMASIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CMASIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

cmasim_check_layers()
cmasim_install_package()
