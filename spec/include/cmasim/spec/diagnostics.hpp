#pragma once
// Compiler-style diagnostics: `file:line:col: error: message`. Loaders collect every problem
// they can find in one pass instead of stopping at the first.
#include <iosfwd>
#include <string>
#include <vector>

namespace cmasim {

// Where an element of a world or model file was written. line and column are 1-based;
// 0 means unknown (e.g. an element made by a command-line override).
struct SourceLoc {
  std::string file;
  int line = 0;
  int column = 0;
};

enum class Severity { Error, Warning, Note };

struct Diagnostic {
  Severity severity = Severity::Error;
  SourceLoc loc;
  std::string message;
};

class Diagnostics {
 public:
  void error(const SourceLoc& loc, std::string message);
  void warning(const SourceLoc& loc, std::string message);
  void note(const SourceLoc& loc, std::string message);

  bool has_errors() const { return error_count_ > 0; }
  int error_count() const { return error_count_; }
  const std::vector<Diagnostic>& all() const { return items_; }

  // Writes every diagnostic, one per line, in the order found.
  void print(std::ostream& os) const;

 private:
  std::vector<Diagnostic> items_;
  int error_count_ = 0;
};

// "file:line:col: error: message" (line/col omitted when unknown).
std::string format_diagnostic(const Diagnostic& d);

}  // namespace cmasim
