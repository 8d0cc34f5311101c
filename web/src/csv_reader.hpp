#pragma once
// The CSV files of a run (trajectory.csv, obstacles.csv, events.csv) read record by record for
// `cmasim view`, every problem as "FILE:LINE:COL: error: ...". Records are bounded (64 KiB), so
// a file of one endless line, or of NUL bytes, costs no more memory than a good one. A quoted
// field may hold commas, quotes and newlines (a community name; see trajectory_writer.cpp).
#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "byte_reader.hpp"

namespace cmasim::web {

inline constexpr std::size_t kMaxProblems = 20;
inline constexpr std::size_t kMaxRecordBytes = std::size_t{1} << 16;

// A bound or a value in a message: "1e+07", "0.5".
std::string shortest(double v);

class Csv {
 public:
  Csv(ByteReader& in, std::string path, std::vector<std::string>& problems);
  // Reads the header; the named columns must all be present. Returns false on a problem.
  bool header(std::initializer_list<const char*> needed);
  int column(const char* name) const;
  // The next record's fields; false at the end or on a problem that ends the file (a truncated
  // last record, an overlong one, a read error). A record with the wrong field count is a
  // problem and is skipped.
  bool row();
  // The field as a number in [lo, hi]; a problem (at the field) and NaN otherwise.
  double number(int col, double lo, double hi);
  // The field as an integer in [lo, hi]; a problem and lo - 1 otherwise.
  long long integer(int col, long long lo, long long hi);
  std::string_view text(int col) const { return fields_[static_cast<std::size_t>(col)]; }
  // Adds "FILE:LINE:COL: error: what" at byte `at` of the current record (0: its start);
  // returns false.
  bool problem(std::size_t at, const std::string& what);
  bool problem_at(int col, const std::string& what);  // at the field
  long line() const { return record_line_; }
  bool full() const { return problems_.size() >= kMaxProblems; }

 private:
  enum class Got { Record, End, Stop };
  Got next_record();
  void split();
  ByteReader& in_;
  std::string path_;
  std::vector<std::string>& problems_;
  std::string record_;
  long record_line_ = 1;
  std::vector<std::string> names_;
  std::vector<std::string_view> fields_;
};

}  // namespace cmasim::web
