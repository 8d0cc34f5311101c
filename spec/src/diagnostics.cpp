#include "cmasim/spec/diagnostics.hpp"

#include <ostream>

#include "cmasim/spec/names.hpp"

namespace cmasim {

void Diagnostics::error(const SourceLoc& loc, std::string message) {
  items_.push_back({Severity::Error, loc, std::move(message)});
  ++error_count_;
}
void Diagnostics::warning(const SourceLoc& loc, std::string message) {
  items_.push_back({Severity::Warning, loc, std::move(message)});
}
void Diagnostics::note(const SourceLoc& loc, std::string message) {
  items_.push_back({Severity::Note, loc, std::move(message)});
}

void Diagnostics::print(std::ostream& os) const {
  for (const Diagnostic& d : items_) os << format_diagnostic(d) << '\n';
}

// File names and messages quote what a file holds (an unknown key, a name): printed through
// printable(), a crafted file can never send a terminal control sequence.
std::string format_diagnostic(const Diagnostic& d) {
  std::string out = d.loc.file.empty() ? std::string("cmasim") : printable(d.loc.file);
  if (d.loc.line > 0) {
    out += ':' + std::to_string(d.loc.line);
    if (d.loc.column > 0) out += ':' + std::to_string(d.loc.column);
  }
  switch (d.severity) {
    case Severity::Error:
      out += ": error: ";
      break;
    case Severity::Warning:
      out += ": warning: ";
      break;
    case Severity::Note:
      out += ": note: ";
      break;
  }
  return out + printable(d.message);
}

}  // namespace cmasim
