#pragma once
// yaml-cpp 0.7, with GCC 12's false-positive -Wdangling-pointer in its node headers silenced
// (the warning fires inside yaml-cpp's own inline code at -O2).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdangling-pointer"
#include <yaml-cpp/yaml.h>
#pragma GCC diagnostic pop
