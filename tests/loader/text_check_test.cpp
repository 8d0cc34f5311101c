// World files must be UTF-8 text: valid multi-byte characters and a UTF-8 byte-order mark load;
// invalid sequences are refused at their byte, columns counting bytes as yaml-cpp's do.
#include <gtest/gtest.h>

#include "test_util.hpp"

namespace cmasim {
namespace {

const std::string kWorld = "duration: 10\narena: {size: [4, 4, 4]}\n";

TEST(TextCheck, Utf8WithByteOrderMarkLoads) {
  Diagnostics diag;
  // U+00E9, U+20AC and U+1F681: two-, three- and four-byte sequences.
  const auto w = test::load_text(
      "\xEF\xBB\xBF" + kWorld + "name: \"caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x9A\x81\"\n", diag);
  ASSERT_NE(w, nullptr) << test::dump(diag);
  EXPECT_EQ(w->name, "caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x9A\x81");
}

TEST(TextCheck, InvalidSequencesAreRefusedAtTheirByte) {
  // An overlong '/', a UTF-16 surrogate, a code point past U+10FFFF, a lone continuation byte
  // and a sequence cut by the end of the file.
  for (const std::string bad :
       {"\xC0\xAF", "\xED\xA0\x80", "\xF4\x90\x80\x80", "\x80", "\xE2\x82"}) {
    Diagnostics diag;
    const bool at_end = bad == "\xE2\x82";
    const std::string text = kWorld + "name: x" + bad + (at_end ? "" : "\n");
    EXPECT_EQ(test::load_text(text, diag), nullptr);
    EXPECT_TRUE(test::has_error(diag, 3, 8, "is not UTF-8 text: invalid byte")) << test::dump(diag);
  }
}

TEST(TextCheck, ColumnsCountBytes) {
  Diagnostics diag;
  test::load_text(kWorld + "physics: {\xC3\xA9: 1, zz: 2}\n", diag);
  EXPECT_TRUE(test::has_error(diag, 3, 18, "unknown key 'zz'")) << test::dump(diag);
}

}  // namespace
}  // namespace cmasim
