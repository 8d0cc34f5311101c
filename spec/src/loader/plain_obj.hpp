#pragma once
// The shipped meshes (models/meshes/*.obj, embedded in the binary) without assimp.
//
// Why: assimp's OBJ importer sets up a 16 MiB line buffer for every file, and filling it costs
// more than everything else in loading a small world (about a third of a 10-drone `cmasim run`'s
// CPU time before this, measured with perf). The shipped meshes use a small part of OBJ: `v x
// y z` and `f a b c` lines with 1-based indices, `o` names and comments. This reads exactly
// that part, and builds what read_mesh_text() builds from assimp's result: one vertex per
// distinct position, in the order the faces first use them (assimp's OBJ importer makes a
// vertex per face corner, and JoinIdenticalVertices keeps the first of equal ones), with
// coordinates converted as assimp's fast_atof converts them (to float: the integer part, plus
// the fraction's digits as an integer times 10^-digits). tests/loader/plain_obj_test.cpp checks
// that both give the same bytes for every embedded mesh.
#include <string_view>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim::loader {

// Fills `out` (unscaled: scale 1, path left to the caller) and returns true if `text` is a plain
// OBJ as above whose faces are all triangles with valid indices; returns false, leaving `out`
// unspecified, for anything else (the caller then uses assimp).
bool read_plain_obj(std::string_view text, MeshData& out);

}  // namespace cmasim::loader
