#pragma once
// yaml-cpp 0.7, with GCC 12's false-positive -Wdangling-pointer in its node headers silenced
// (the warning fires inside yaml-cpp's own inline code at -O2). Clang has no such warning.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdangling-pointer"
#endif
#include <yaml-cpp/yaml.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
