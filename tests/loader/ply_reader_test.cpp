// The PLY reader (spec/src/loader/ply_reader.hpp): the same mesh from ASCII and both binary byte
// orders, polygons fanned, points and lines dropped, unknown elements skipped by their sizes,
// and every malformed body refused with a reason, never read past. The fuzz seeds that broke
// assimp's PLY reader are read here too.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "loader/mesh_loader.hpp"
#include "loader/ply_reader.hpp"

namespace cmasim::loader {
namespace {

// A binary body: values appended in the given byte order.
struct Bytes {
  bool little = true;
  std::string s;
  template <class T>
  Bytes& put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof v);
    if (little != (std::endian::native == std::endian::little))
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    s.append(b, sizeof b);
    return *this;
  }
};

// A unit square as one quad, plus a point face, with a colour property between y and z and an
// unknown element (with a list) before the vertices.
std::string square(const std::string& format) {
  const std::string header = "ply\nformat " + format +
                             " 1.0\ncomment end_header in a comment is not the end\n"
                             "element edge 1\nproperty list uchar int pair\n"
                             "element vertex 5\nproperty float x\nproperty float y\n"
                             "property uchar red\nproperty double z\n"
                             "element face 2\nproperty list uchar uint vertex_indices\n"
                             "end_header\n";
  if (format == "ascii")
    return header + "2 0 1\n0 0 7 0\n1 0 7 0\n1 1 7 0\n0 1 7 0\n9 9 7 9\n4 0 1 2 3\n1 4\n";
  Bytes b;
  b.little = format == "binary_little_endian";
  b.put<std::uint8_t>(2).put<std::int32_t>(0).put<std::int32_t>(1);
  const float xy[5][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {9, 9}};
  for (int i = 0; i < 5; ++i)
    b.put<float>(xy[i][0]).put<float>(xy[i][1]).put<std::uint8_t>(7).put<double>(i == 4 ? 9 : 0);
  b.put<std::uint8_t>(4)
      .put<std::uint32_t>(0)
      .put<std::uint32_t>(1)
      .put<std::uint32_t>(2)
      .put<std::uint32_t>(3);
  b.put<std::uint8_t>(1).put<std::uint32_t>(4);
  return header + b.s;
}

TEST(PlyReader, AsciiAndBothByteOrdersGiveTheSameFannedSquare) {
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    MeshData m;
    ASSERT_EQ(read_ply(square(format), m), "") << format;
    // The point face (vertex 4) is dropped, and so is the vertex only it used.
    ASSERT_EQ(m.vertices.size(), 4u) << format;
    ASSERT_EQ(m.triangles.size(), 2u) << format;
    EXPECT_EQ(m.triangles[0], (std::array<std::uint32_t, 3>{0, 1, 2})) << format;
    EXPECT_EQ(m.triangles[1], (std::array<std::uint32_t, 3>{0, 2, 3})) << format;
    EXPECT_EQ(m.vertices[2], Vec3(1, 1, 0)) << format;
  }
}

TEST(PlyReader, VerticesAfterFacesAndTheVertexIndexSpellingAreRead) {
  const std::string t =
      "ply\r\nformat ascii 1.0\r\nelement face 1\r\nproperty list uchar int vertex_index\r\n"
      "element vertex 3\r\nproperty double x\r\nproperty double y\r\nproperty double z\r\n"
      "end_header\r\n3 2 1 0\r\n0 0 0.125\r\n1 0 0\r\n0 1 0\r\n";
  MeshData m;
  ASSERT_EQ(read_ply(t, m), "");
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.vertices[m.triangles[0][2]], Vec3(0, 0, 0.125));  // doubles kept as given
}

std::string refusal(const std::string& text) {
  MeshData m;
  return read_ply(text, m);
}

const std::string kTriangleHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";

TEST(PlyReader, MalformedBodiesAreRefusedWithAReason) {
  EXPECT_NE(refusal(kTriangleHeader + "0 0 0\n1 0 0\n0 1 0\n0\n")
                .find("has a face without vertices (face 0)"),
            std::string::npos);
  EXPECT_NE(refusal(kTriangleHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n").find("past its 3"),
            std::string::npos);
  EXPECT_NE(refusal(kTriangleHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n").find("out of range"),
            std::string::npos);
  EXPECT_NE(refusal(kTriangleHeader + "0 0 0\n1 0 0\n").find("more than its body holds"),
            std::string::npos);
  EXPECT_NE(refusal(kTriangleHeader + "0 0 0\n1 0 0\n0 1          \n")
                .find("ends or is malformed in vertex 2"),
            std::string::npos);
  EXPECT_NE(refusal(kTriangleHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n").find("malformed"),
            std::string::npos);
  EXPECT_NE(refusal(kTriangleHeader + "0 0 nan\n1 0 0\n0 1 0\n3 0 1 2\n").find("non-finite"),
            std::string::npos);
  EXPECT_NE(refusal(kTriangleHeader + "0 0 0\n1 0 0\n0 1 0\n200 0 1 2\n").find("longer than"),
            std::string::npos);
  // A binary list whose length runs past the file.
  Bytes b;
  for (int i = 0; i < 9; ++i) b.put<float>(0);
  b.put<std::uint8_t>(255).put<std::int32_t>(0);
  std::string bin = kTriangleHeader;
  bin.replace(bin.find("ascii"), 5, "binary_little_endian");
  EXPECT_NE(refusal(bin + b.s).find("longer than the rest of the file"), std::string::npos);
}

TEST(PlyReader, HeadersAreReadStrictly) {
  PlyHeader h;
  // The fuzz input that made assimp read past its buffer: "end_header" not alone on its line.
  std::string t = kTriangleHeader;
  t.replace(t.find("end_header\n"), 11, "end_headery fl\n");
  EXPECT_NE(parse_ply_header(t, 100, h).find("not a PLY header line"), std::string::npos);
  t = kTriangleHeader;
  t.replace(t.find("end_header\n"), 11, "end_header extra\n");
  EXPECT_NE(parse_ply_header(t, 100, h).find("more than 'end_header'"), std::string::npos);
  EXPECT_NE(parse_ply_header("ply\nformat ascii 1.0\n", 100, h).find("no 'end_header'"),
            std::string::npos);
  EXPECT_NE(parse_ply_header(" xply\nend_header\n", 100, h).find("'ply'"), std::string::npos);
  EXPECT_NE(parse_ply_header("ply\nelement vertex 1\nend_header\n", 100, h).find("'format'"),
            std::string::npos);
  EXPECT_NE(parse_ply_header("ply\nformat ascii 1.0\nproperty float x\nend_header\n", 100, h)
                .find("outside any element"),
            std::string::npos);
  EXPECT_NE(parse_ply_header("ply\nformat ascii 1.0\nelement v 1\nproperty list float int x\n"
                             "end_header\n",
                             100, h)
                .find("not 'property"),
            std::string::npos);
  EXPECT_NE(
      parse_ply_header("ply\nformat ascii 1.0\nelement v 1\nelement v 2\nend_header\n", 100, h)
          .find("repeats element 'v'"),
      std::string::npos);
  // Counts are bounded by the header alone, before anything is allocated: 4e9 faces.
  EXPECT_NE(parse_ply_header("ply\nformat binary_little_endian 1.0\nelement face 4000000000\n"
                             "property list uchar int vertex_indices\nend_header\n",
                             100, h)
                .find("more than the 100 allowed"),
            std::string::npos);
  ASSERT_EQ(parse_ply_header(kTriangleHeader, 100, h), "");
  EXPECT_EQ(h.body_offset, kTriangleHeader.size());
  ASSERT_EQ(h.elements.size(), 2u);
  EXPECT_EQ(h.elements[1].properties[0].name, "vertex_indices");
}

TEST(PlyReader, AFaceCountOfFourBillionIsRefusedFromTheHeader) {
  MeshData m;
  const std::string e =
      read_mesh_text("big.ply",
                     "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                     "property float y\nproperty float z\nelement face 4000000000\n"
                     "property list uchar int vertex_indices\nend_header\n",
                     1.0, m);
  EXPECT_NE(e.find("more than the 6000000 allowed"), std::string::npos) << e;
}

// Every PLY fuzz seed, among them the ones that broke assimp, is read or refused.
TEST(PlyReader, TheFuzzSeedsAreReadOrRefused) {
  for (const char* name :
       {"ascii.ply", "binary.ply", "ply_1e9_header.ply", "ply_assimp_leak.ply",
        "ply_garbled_header_hang.ply", "ply_zero_index_face.ply", "ply_end_header_overread.ply"}) {
    std::ifstream in(std::string(CMASIM_SOURCE_DIR) + "/tests/fuzz/mesh_seeds/" + name,
                     std::ios::binary);
    ASSERT_TRUE(in) << name;
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str().substr(1);  // the first byte picks the fuzz format
    MeshData m;
    const std::string e = read_mesh_text(name, text, 1.0, m);
    const bool good = std::string(name) == "ascii.ply" || std::string(name) == "binary.ply";
    EXPECT_EQ(e.empty(), good) << name << ": " << e;
    if (good) {
      EXPECT_FALSE(m.triangles.empty()) << name;
    }
  }
}

}  // namespace
}  // namespace cmasim::loader
