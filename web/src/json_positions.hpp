#pragma once
// The bytes nlohmann's JSON lexer reads from a ByteReader, with the line and column where the
// last token began: its SAX events carry no position, and a value's event comes right after
// its token is read, so a handler can locate every value (scene_json.cpp).
#include <algorithm>
#include <cstddef>
#include <iterator>

#include "byte_reader.hpp"
#include "scene_json.hpp"

namespace cmasim::web {

// Tracks strings (and their escapes) to tell a token's first byte from its others.
class JsonInput {
 public:
  explicit JsonInput(ByteReader& in) : in_(in) {}
  int peek() { return in_.peek(); }
  void advance() {
    const int c = in_.peek();
    if (c < 0) return;
    in_.advance();
    if (in_string_) {
      if (escape_)
        escape_ = false;
      else if (c == '\\')
        escape_ = true;
      else if (c == '"')
        in_string_ = false;
      return;
    }
    const bool space = c == ' ' || c == '\t' || c == '\n' || c == '\r';
    const bool separator = space || c == ',' || c == ':' || c == ']' || c == '}';
    const bool opener = c == '[' || c == '{' || c == '"';
    if (opener || (!separator && after_separator_)) token_ = {in_.line(), in_.column()};
    in_string_ = c == '"';
    after_separator_ = separator || c == '[' || c == '{';
  }
  Where token() const { return token_; }
  Where here() const { return {in_.line(), std::max(1L, in_.column())}; }
  const std::string& error() const { return in_.error(); }

 private:
  ByteReader& in_;
  bool in_string_ = false, escape_ = false, after_separator_ = true;
  Where token_{1, 1};
};

// The input iterator nlohmann::json::sax_parse reads JsonInput through.
struct JsonIterator {
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = char;
  JsonInput* in = nullptr;  // null: the end
  char operator*() const { return static_cast<char>(in->peek()); }
  JsonIterator& operator++() {
    in->advance();
    return *this;
  }
  JsonIterator operator++(int) {
    JsonIterator old = *this;
    in->advance();
    return old;
  }
  bool done() const { return in == nullptr || in->peek() < 0; }
  bool operator==(const JsonIterator& o) const { return done() == o.done(); }
};

}  // namespace cmasim::web
