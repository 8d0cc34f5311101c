#include "csv_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

#include "printable.hpp"

namespace cmasim::web {

std::string shortest(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

Csv::Csv(ByteReader& in, std::string path, std::vector<std::string>& problems)
    : in_(in), path_(std::move(path)), problems_(problems) {}

bool Csv::header(std::initializer_list<const char*> needed) {
  const Got got = next_record();
  if (got == Got::Stop) return false;
  if (got == Got::End) return problem(0, "empty file (no header line)");
  split();
  for (const std::string_view f : fields_) names_.emplace_back(f);
  bool ok = true;
  for (const char* n : needed) {
    if (std::find(names_.begin(), names_.end(), n) == names_.end())
      ok = problem(0, std::string("missing column '") + n + "'");
  }
  return ok;
}

int Csv::column(const char* name) const {
  return static_cast<int>(std::find(names_.begin(), names_.end(), name) - names_.begin());
}

bool Csv::row() {
  for (;;) {
    if (full()) return false;
    const Got got = next_record();
    if (got != Got::Record) return false;
    split();
    if (fields_.size() == names_.size()) return true;
    problem(0, "expected " + std::to_string(names_.size()) + " fields, got " +
                   std::to_string(fields_.size()));
  }
}

Csv::Got Csv::next_record() {
  record_.clear();
  record_line_ = in_.line();  // a record starts a line
  bool quoted = false;
  for (;;) {
    const int c = in_.peek();
    if (c < 0) break;
    in_.advance();
    if (c == '"') quoted = !quoted;
    if (c == '\n' && !quoted) return Got::Record;
    if (record_.size() >= kMaxRecordBytes) {
      problem(0, "a line longer than " + std::to_string(kMaxRecordBytes) +
                     " bytes (not a file a run writes)");
      return Got::Stop;
    }
    record_ += static_cast<char>(c);
  }
  if (!in_.error().empty()) {
    problem(record_.size(), "cannot read on: " + in_.error());
    return Got::Stop;
  }
  if (record_.empty()) return Got::End;
  problem(record_.size(), quoted
                              ? "a quoted field is not closed (the run did not finish writing "
                                "this file?)"
                              : "truncated last line (the run did not finish writing this file)");
  return Got::Stop;
}

void Csv::split() {
  // Only numeric columns and the contact kind are read: a quoted field is kept whole.
  fields_.clear();
  std::size_t start = 0;
  bool quoted = false;
  for (std::size_t i = 0; i <= record_.size(); ++i) {
    if (i < record_.size() && record_[i] == '"') quoted = !quoted;
    if (i == record_.size() || (record_[i] == ',' && !quoted)) {
      fields_.emplace_back(record_.data() + start, i - start);
      start = i + 1;
    }
  }
}

double Csv::number(int col, double lo, double hi) {
  const std::string_view f = fields_[static_cast<std::size_t>(col)];
  const std::string& name = names_[static_cast<std::size_t>(col)];
  double v = 0.0;
  const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
  if (r.ec != std::errc() || r.ptr != f.data() + f.size() || !std::isfinite(v)) {
    problem_at(col, "expected a number in column '" + name + "', got '" + printable(f) + "'");
    return std::numeric_limits<double>::quiet_NaN();
  }
  if (!(v >= lo && v <= hi)) {
    problem_at(col, "column '" + name + "' is " + printable(f) + ", outside [" + shortest(lo) +
                        ", " + shortest(hi) + "]");
    return std::numeric_limits<double>::quiet_NaN();
  }
  return v;
}

long long Csv::integer(int col, long long lo, long long hi) {
  const std::string_view f = fields_[static_cast<std::size_t>(col)];
  long long v = 0;
  const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
  if (r.ec != std::errc() || r.ptr != f.data() + f.size()) {
    problem_at(col, "expected an integer in column '" + names_[static_cast<std::size_t>(col)] +
                        "', got '" + printable(f) + "'");
    return lo - 1;
  }
  if (v < lo || v > hi) {
    problem_at(col, "column '" + names_[static_cast<std::size_t>(col)] + "' is " +
                        std::to_string(v) + ", outside [" + std::to_string(lo) + ", " +
                        std::to_string(hi) + "]");
    return lo - 1;
  }
  return v;
}

bool Csv::problem_at(int col, const std::string& what) {
  const std::string_view f = fields_[static_cast<std::size_t>(col)];
  return problem(static_cast<std::size_t>(f.data() - record_.data()), what);
}

bool Csv::problem(std::size_t at, const std::string& what) {
  if (full()) return false;
  // The line and column of byte `at` of the record (a quoted field may hold newlines).
  long line = record_line_;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < at && i < record_.size(); ++i) {
    if (record_[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  problems_.push_back(path_ + ":" + std::to_string(line) + ":" +
                      std::to_string(at - line_start + 1) + ": error: " + what);
  return false;
}

}  // namespace cmasim::web
