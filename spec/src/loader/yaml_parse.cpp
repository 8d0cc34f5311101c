#include "loader/yaml_parse.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <unordered_map>
#include <utility>
#include <vector>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include "cmasim/outdir/read_at.hpp"
#include "loader/yaml_reader.hpp"

namespace cmasim::loader {

namespace {

// Length of the UTF-8 sequence starting at text[i] (1 to 4), or 0 if it is not valid UTF-8
// (overlong forms, surrogates and code points past U+10FFFF included).
int utf8_length(std::string_view text, std::size_t i) {
  const auto at = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = at(i);
  if (c < 0x80) return 1;
  int n = 0;
  unsigned lo = 0x80, hi = 0xBF;  // allowed range of the second byte
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + static_cast<std::size_t>(n) > text.size()) return 0;
  if (at(i + 1) < lo || at(i + 1) > hi) return 0;
  for (int k = 2; k < n; ++k)
    if (at(i + k) < 0x80 || at(i + k) > 0xBF) return 0;
  return n;
}

std::string hex_byte(unsigned char c) {
  static constexpr char kDigits[] = "0123456789abcdef";
  return std::string("0x") + kDigits[c >> 4] + kDigits[c & 15];
}

// World and model files are UTF-8 text. yaml-cpp reads NUL as the end of input, mis-positions
// some control bytes and silently decodes UTF-16: refuse all of them up front, at their own
// position, with what the file most likely is.
bool check_text(std::string_view text, const std::string& display_name, std::string_view what,
                Diagnostics& diag) {
  const std::string the = "the " + std::string(what);
  if (text.starts_with("\xFF\xFE") || text.starts_with("\xFE\xFF") ||
      text.starts_with(std::string_view("\0\0\xFE\xFF", 4))) {
    diag.error({display_name, 1, 1}, the + " is UTF-16 or UTF-32 text (it starts with a " +
                                         "byte-order mark); save it as UTF-8");
    return false;
  }
  int line = 1, col = 1;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == 0 || (c < 0x20 && c != '\n' && c != '\r' && c != '\t') || c == 0x7f) {
      std::string msg = the + " is not text: control byte " + hex_byte(c);
      if (c == 0) msg += " (binary data, or UTF-16 text without a byte-order mark?)";
      diag.error({display_name, line, col}, msg);
      return false;
    }
    const int n = utf8_length(text, i);
    if (n == 0) {
      diag.error({display_name, line, col},
                 the + " is not UTF-8 text: invalid byte " + hex_byte(c) + "; save it as UTF-8");
      return false;
    }
    if (c == '\r' && (i + 1 == text.size() || text[i + 1] != '\n')) {
      diag.error({display_name, line, col},
                 the +
                     " has a line that ends in a lone carriage return (CR, classic Mac OS line "
                     "endings); save it with LF (or CRLF) line endings");
      return false;
    }
    if (c == '\n') {
      ++line, col = 1;
    } else {
      col += n;  // columns count bytes, as yaml-cpp's marks do
    }
    i += static_cast<std::size_t>(n);
  }
  return true;
}

// Walks the YAML events without building a tree: counts the nodes (so that a bomb of a million
// tiny nodes is refused before yaml-cpp spends ~500 bytes on each), refuses explicit tags and
// finds a second document. Throws YAML exceptions for syntax errors, like YAML::Load.
// An alias counts as every node it stands for: yaml-cpp builds it once, but whatever walks the
// tree (a reader, a canonical form, an emitter without anchors) sees it expanded, and ten lines
// of aliases of aliases stand for 10^10 nodes (issue 26: a 450-byte sweep spec reached 17.8 GB).
// So the node bound holds for the tree as it is walked, and every walk of a parsed file is
// bounded by it.
class PreScan : public YAML::EventHandler {
 public:
  PreScan(Reader& r, std::string_view what, std::string_view text)
      : r_(r), what_(what), text_(text) {}
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ == 2) {
      const std::size_t at = mark.pos >= 0 ? static_cast<std::size_t>(mark.pos) : 0;
      if (at < text_.size() && text_.substr(at).starts_with("---"))
        r_.error(r_.loc(mark), "a second YAML document starts here (after '---'); the " +
                                   std::string(what_) + " must hold exactly one");
      else
        r_.error(r_.loc(mark),
                 "YAML syntax error: this does not continue the document above "
                 "(the YAML parser starts a second document here); the " +
                     std::string(what_) + " must be one map of keys");
      // The file is refused whatever follows, and nothing after this point is read: yaml-cpp
      // can start an empty document after every token of some broken lines (", a: {b: c" at
      // the top level makes 2 million nodes of them: 0.2 s, and 3.6 s under the fuzzer's ASan).
      throw SecondDocument{};
    }
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t anchor) override { leaf(anchor); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto it = expanded_.find(anchor);
    // An anchor still open: the alias is inside the node it names, a tree that contains itself
    // (yaml-cpp builds the cycle, and every walk of it recurses without end).
    if (it == expanded_.end()) throw CyclicAlias{mark};
    add(it->second, &mark);
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string&) override {
    leaf(anchor);
    check_tag(mark, tag);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(anchor);
    check_tag(mark, tag);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(anchor);
    check_tag(mark, tag);
  }
  void OnMapEnd() override { close(); }

  struct TooManyNodes {
    std::optional<YAML::Mark> alias;  // the alias that went past the bound, if one did
  };
  struct CyclicAlias {
    YAML::Mark mark;
  };
  struct SecondDocument {};
  bool tags_ok() const { return tags_ok_; }

 private:
  // `n` more nodes as walked (an alias: the size of its anchor's node).
  void add(std::size_t n, const YAML::Mark* alias = nullptr) {
    nodes_ += n;
    if (nodes_ > kMaxYamlNodes)
      throw TooManyNodes{alias ? std::optional<YAML::Mark>(*alias) : std::nullopt};
  }
  void leaf(YAML::anchor_t anchor) {
    add(1);
    if (anchor) expanded_[anchor] = 1;
  }
  void open(YAML::anchor_t anchor) {
    add(1);
    open_.push_back({anchor, nodes_ - 1});
  }
  void close() {
    if (open_.empty()) return;
    const auto [anchor, first] = open_.back();
    open_.pop_back();
    if (anchor) expanded_[anchor] = nodes_ - first;
  }
  // "?" is an untagged plain node and "!" a quoted scalar; anything else was written out.
  void check_tag(const YAML::Mark& mark, const std::string& tag) {
    if (tag.empty() || tag == "?" || tag == "!") return;
    tags_ok_ = false;
    if (++tag_errors_ > 20) return;  // enough to see the pattern
    std::string shown = tag;
    if (shown.starts_with("tag:yaml.org,2002:")) shown = "!!" + shown.substr(18);
    r_.error(r_.loc(mark), "explicit YAML tag '" + shown + "' is not supported (a tag could " +
                               "make a number a string and back); write the value plainly");
  }
  Reader& r_;
  std::string_view what_;
  std::string_view text_;
  std::size_t nodes_ = 0;                                     // as walked: aliases expanded
  std::unordered_map<YAML::anchor_t, std::size_t> expanded_;  // closed anchors: nodes as walked
  std::vector<std::pair<YAML::anchor_t, std::size_t>>
      open_;  // open lists and maps: nodes_ at start
  int documents_ = 0;
  int tag_errors_ = 0;
  bool tags_ok_ = true;
};

}  // namespace

bool stat_regular_file(const std::string& path, std::uint64_t max_bytes, std::uint64_t& size,
                       std::string& error) {
  const auto fail = [&](const std::string& what) {
    error = "'" + path + "' " + what;
    return false;
  };
  if (path.empty()) return fail("is an empty file name");
  if (path.find('\0') != std::string::npos) return fail("contains a NUL byte");
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int e = errno;
    if (e == ENOENT) return fail("not found (no such file)");
    if (e == ENOTDIR) return fail("not found (a part of the path is not a directory)");
    if (e == ELOOP) return fail("cannot be read: too many levels of symbolic links");
    if (e == ENAMETOOLONG) return fail("cannot be read: the name is too long");
    if (e == EACCES) return fail("cannot be read: permission denied");
    return fail(std::string("cannot be read: ") + std::strerror(e));
  }
  if (S_ISDIR(st.st_mode)) return fail("is a directory, not a file");
  if (S_ISFIFO(st.st_mode)) return fail("is a FIFO (named pipe), not a file");
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return fail("is a device, not a file");
  if (S_ISSOCK(st.st_mode)) return fail("is a socket, not a file");
  if (!S_ISREG(st.st_mode)) return fail("is not a regular file");
  size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes)
    return fail("is " + std::to_string(size) + " bytes, more than the " +
                std::to_string(max_bytes) + " allowed");
  return true;
}

bool read_whole_file(const std::string& path, std::uint64_t max_bytes, std::string& text,
                     std::string& error) {
  const auto fail = [&](const std::string& what) {
    error = "'" + path + "' " + what;
    return false;
  };
  // O_NONBLOCK: if the file was swapped for a FIFO since it was checked, open does not hang.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) {
    const int e = errno;
    if (e == EACCES) return fail("cannot be read: permission denied");
    if (e == ENOENT) return fail("not found (no such file)");
    return fail(std::string("cannot be opened: ") + std::strerror(e));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return fail("is not a regular file");
  }
  const int r = read_bounded(fd, static_cast<std::uint64_t>(st.st_size), max_bytes, text);
  ::close(fd);
  if (r > 0) return fail(std::string("cannot be read: ") + std::strerror(r));
  if (r < 0) return fail("is larger than the " + std::to_string(max_bytes) + " bytes allowed");
  return true;
}

std::optional<std::string> read_text_file(const std::string& path, std::string& error) {
  std::uint64_t size = 0;
  std::string text;
  if (!stat_regular_file(path, kMaxFileBytes, size, error) ||
      !read_whole_file(path, kMaxFileBytes, text, error))
    return std::nullopt;
  return text;
}

std::optional<YAML::Node> parse_yaml_map(std::string_view text, const std::string& display_name,
                                         std::string_view what, Diagnostics& diag) {
  Reader r(display_name, diag);
  SourceLoc start = r.loc(YAML::Mark());  // line 1, column 1
  if (text.size() > kMaxFileBytes) {
    diag.error(start, "the " + std::string(what) + " is larger than " +
                          std::to_string(kMaxFileBytes) + " bytes");
    return std::nullopt;
  }
  if (!check_text(text, display_name, what, diag)) return std::nullopt;
  YAML::Node root;
  try {
    const std::string copy(text);
    {
      std::istringstream in(copy);
      YAML::Parser parser(in);
      PreScan scan(r, what, copy);
      try {
        while (parser.HandleNextDocument(scan)) {
        }
      } catch (const PreScan::SecondDocument&) {
        return std::nullopt;  // reported by the scan
      } catch (const PreScan::TooManyNodes& e) {
        if (e.alias)
          diag.error(r.loc(*e.alias), "this YAML alias takes the " + std::string(what) + " past " +
                                          std::to_string(kMaxYamlNodes) +
                                          " YAML nodes (values, lists and maps), counting each "
                                          "alias as the nodes it repeats; no world needs that "
                                          "many (an alias bomb?)");
        else
          diag.error(start, "the " + std::string(what) + " has more than " +
                                std::to_string(kMaxYamlNodes) +
                                " YAML nodes (values, lists and maps); no world needs that many");
        return std::nullopt;
      } catch (const PreScan::CyclicAlias& e) {
        diag.error(r.loc(e.mark),
                   "this YAML alias refers to a node that contains it (a tree that "
                   "contains itself)");
        return std::nullopt;
      }
      if (!scan.tags_ok()) return std::nullopt;
    }
    root = YAML::Load(copy);
  } catch (const YAML::DeepRecursion& e) {
    diag.error(r.loc(e.mark),
               "YAML syntax error: nested more than " + std::to_string(e.depth()) + " levels deep");
    return std::nullopt;
  } catch (const YAML::Exception& e) {
    diag.error(r.loc(e.mark), "YAML syntax error: " + e.msg);
    return std::nullopt;
  } catch (const std::exception& e) {
    diag.error(start, std::string("cannot parse the ") + std::string(what) + ": " + e.what());
    return std::nullopt;
  }
  if (!root.IsDefined() || root.IsNull()) {
    diag.error(start, "the " + std::string(what) + " is empty: expected a map of keys");
    return std::nullopt;
  }
  if (!root.IsMap()) {
    // Not the node's text: a file that is not a world (`model: /etc/passwd`) is never echoed.
    const char* got = root.IsSequence() ? "a sequence"
                      : root.IsScalar() ? "a single value"
                                        : "something else";
    diag.error(r.loc(root), "the top level of the " + std::string(what) +
                                " must be a map of keys, got " + got + " (is this a " +
                                std::string(what) + " at all?)");
    return std::nullopt;
  }
  return root;
}

}  // namespace cmasim::loader
