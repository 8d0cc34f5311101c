// The shipped OBJ meshes are read without assimp (spec/src/loader/plain_obj.hpp); that reader
// must give exactly what assimp gives, or worlds using them would change.
#include "loader/plain_obj.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "cmasim/spec/embedded_files.hpp"
#include "loader/mesh_loader.hpp"

namespace cmasim::loader {
namespace {

void expect_same_bytes(const MeshData& a, const MeshData& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  EXPECT_EQ(0, std::memcmp(a.vertices.data(), b.vertices.data(), a.vertices.size() * sizeof(Vec3)));
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.aabb_min, b.aabb_min);
  EXPECT_EQ(a.aabb_max, b.aabb_max);
  EXPECT_EQ(a.scale, b.scale);
  EXPECT_EQ(a.path, b.path);
}

TEST(PlainObj, EveryEmbeddedMeshReadsAsAssimpReadsIt) {
  int meshes = 0;
  for (const EmbeddedFile& f : embedded_files()) {
    if (!f.path.ends_with(".obj")) continue;
    ++meshes;
    const std::string path = std::string(kBuiltinPrefix) + std::string(f.path);
    SCOPED_TRACE(path);
    MeshData plain;
    ASSERT_TRUE(read_plain_obj(f.text, plain)) << "the shipped mesh is no longer plain OBJ";
    for (const double scale : {1.0, 0.06, 0.37, 3.0}) {
      MeshData through_assimp, through_loader;
      ASSERT_EQ("", read_mesh_text(path, f.text, scale, through_assimp));
      ASSERT_EQ("", read_mesh(path, scale, through_loader));  // takes the plain path
      expect_same_bytes(through_loader, through_assimp);
    }
  }
  EXPECT_GE(meshes, 2);  // quadrotor.obj and crate.obj
}

// Coordinates as assimp's fast_atof reads them, which is not always the correctly rounded
// float: checked on text that is not shipped, against assimp itself.
TEST(PlainObj, CoordinatesAndSharedVerticesMatchAssimpOnOtherText) {
  const std::string text =
      "# a test\no t\n"
      "v 12.345678 -0.000000 7\n"
      "v 0.1 0.2 0.3\n"
      "v -123456.987654321 1.000001 0.333333333333333\n"
      "v 12.345678 0 7.0\n"  // the same position as vertex 1
      "f 1 2 3\nf 4 3 2\nf 2 1 3\n";
  MeshData plain, through_assimp;
  ASSERT_TRUE(read_plain_obj(text, plain));
  ASSERT_EQ("", read_mesh_text("t.obj", text, 1.0, through_assimp));
  plain.path = "t.obj";
  expect_same_bytes(plain, through_assimp);
  EXPECT_EQ(plain.vertices.size(), 3u);
}

TEST(PlainObj, AnythingElseIsLeftToAssimp) {
  MeshData m;
  for (const char* text : {
           "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 4 3\n",  // a quad
           "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/2 3/3\n",       // texture indices
           "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n",          // relative indices
           "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",             // past the vertices
           "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",             // index 0
           "v 1e3 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",           // an exponent
           "v 0 0 0 1\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",           // a w coordinate
           "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",               // too few
           "g box\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",      // a group
           "v 0 0 0\nv 1 0 0\nv 0 1 0\n",                      // no faces
           "v . 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",             // not a number
           "v 0 0 0\nv 1 0 0\nv 0 1 0\n f 1 2 3\n",            // a leading blank
           "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 \n",            // a trailing blank
           "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n",     // CR LF
           "v 0  0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",            // two spaces
       }) {
    SCOPED_TRACE(text);
    EXPECT_FALSE(read_plain_obj(text, m));
  }
}

}  // namespace
}  // namespace cmasim::loader
