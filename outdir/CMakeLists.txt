# cmasim_outdir: the output folder. Every result file of every command is written through an
# OutputDir (one O_DIRECTORY|O_NOFOLLOW folder fd; files created with openat O_EXCL|O_NOFOLLOW and
# renamed with renameat), so nothing is written outside the output folder and no link inside it
# is followed (docs/security.md). POSIX and the standard library only: the loader (world names
# must be one safe path component), render, recording and the exports all link it.
file(GLOB CMASIM_OUTDIR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cmasim_outdir STATIC ${CMASIM_OUTDIR_SOURCES})
target_include_directories(cmasim_outdir PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
cmasim_defaults(cmasim_outdir)
cmasim_install_library(cmasim_outdir outdir)
