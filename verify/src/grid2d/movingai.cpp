#include "cmasim/planner/grid2d/movingai.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

namespace cmasim::planner::grid2d {
namespace {

// Splits text into lines (dropping a trailing '\r'), remembering line numbers.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line = text_.substr(pos_, stop - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = stop + 1;
    ++number_;
    return true;
  }
  int number() const { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

bool fail(ParseError& e, std::string_view file, int line, int col, std::string message) {
  e.file = std::string(file);
  e.line = line;
  e.col = col;
  e.message = std::move(message);
  return false;
}

bool parse_int(std::string_view s, long& v) {
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && ptr == s.data() + s.size();
}

bool parse_double(std::string_view s, double& v) {
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(v);
}

// One UTF-8 character at text[pos]; advances pos. Returns false (advancing one byte) for an
// invalid or overlong sequence.
bool decode_utf8(std::string_view text, std::size_t& pos, char32_t& cp) {
  const auto b = static_cast<unsigned char>(text[pos]);
  int extra = 0;
  char32_t min = 0;
  if (b < 0x80) {
    cp = b;
    ++pos;
    return true;
  } else if ((b & 0xE0) == 0xC0) {
    extra = 1, cp = b & 0x1F, min = 0x80;
  } else if ((b & 0xF0) == 0xE0) {
    extra = 2, cp = b & 0x0F, min = 0x800;
  } else if ((b & 0xF8) == 0xF0) {
    extra = 3, cp = b & 0x07, min = 0x10000;
  } else {
    cp = b;
    ++pos;
    return false;
  }
  if (pos + extra >= text.size()) {
    cp = b;
    ++pos;
    return false;
  }
  for (int k = 1; k <= extra; ++k) {
    const auto c = static_cast<unsigned char>(text[pos + k]);
    if ((c & 0xC0) != 0x80) {
      cp = b;
      ++pos;
      return false;
    }
    cp = (cp << 6) | (c & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) {
    cp = b;
    ++pos;
    return false;
  }
  pos += extra + 1;
  return true;
}

// 1-based column in characters of byte offset `pos` in `line` (continuation bytes of UTF-8
// sequences are not characters).
int char_column(std::string_view line, std::size_t pos) {
  int col = 1;
  for (std::size_t i = 0; i < pos && i < line.size(); ++i)
    if ((static_cast<unsigned char>(line[i]) & 0xC0) != 0x80) ++col;
  return col;
}

std::string describe_char(char32_t cp, bool valid) {
  char buf[64];
  if (!valid) {
    std::snprintf(buf, sizeof buf, "invalid UTF-8 byte 0x%02X", static_cast<unsigned>(cp));
  } else if (cp >= 0x21 && cp <= 0x7E) {
    std::snprintf(buf, sizeof buf, "unknown map character '%c'", static_cast<char>(cp));
  } else {
    std::snprintf(buf, sizeof buf, "unknown map character U+%04X", static_cast<unsigned>(cp));
  }
  return std::string(buf) + "; expected one of . G S (passable) or @ O T W (blocked)";
}

// The unit of the last printed digit of a decimal number ("5.65685" -> 1e-5, "12" -> 1,
// "1.5e2" -> 10).
double printed_unit_of(std::string_view s) {
  const std::size_t e = s.find_first_of("eE");
  const std::string_view mantissa = s.substr(0, e);
  const std::size_t dot = mantissa.find('.');
  const long decimals =
      dot == std::string_view::npos ? 0 : static_cast<long>(mantissa.size() - dot - 1);
  long exponent = 0;
  if (e != std::string_view::npos) {
    std::string_view x = s.substr(e + 1);
    if (!x.empty() && x[0] == '+') x.remove_prefix(1);
    std::from_chars(x.data(), x.data() + x.size(), exponent);
  }
  return std::pow(10.0, static_cast<double>(std::clamp(exponent - decimals, -340L, 308L)));
}

// "key value" header line; returns false with an error if it does not match.
bool header_value(std::string_view line, std::string_view key, std::string_view file, int number,
                  std::string_view& value, ParseError& e) {
  if (line.substr(0, key.size()) != key || line.size() <= key.size() || line[key.size()] != ' ')
    return fail(e, file, number, 1, "expected '" + std::string(key) + " <value>'");
  value = line.substr(key.size() + 1);
  return true;
}

}  // namespace

std::string ParseError::format() const {
  std::string s =
      file + ":" + std::to_string(line) + ":" + std::to_string(col) + ": error: " + message;
  for (const Problem& p : more)
    s += "\n" + file + ":" + std::to_string(p.line) + ":" + std::to_string(p.col) +
         ": error: " + p.message;
  if (unreported > 0)
    s += "\n" + file + ": error: " + std::to_string(unreported) + " more problems not shown";
  return s;
}

double published_tolerance(const MovingAiScenario& s) {
  return 0.5 * s.printed_unit + kPublishedRelativeTolerance * std::abs(s.optimal);
}

OccupancyGrid MovingAiMap::to_grid() const {
  OccupancyGrid grid(width, height, 1.0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) grid.set_blocked(x, y, is_blocked(x, y));
  return grid;
}

bool parse_movingai_map(std::string_view text, std::string_view file, MovingAiMap& out,
                        ParseError& e) {
  LineReader r(text);
  std::string_view line, value;
  if (!r.next(line)) return fail(e, file, 1, 1, "empty file, expected 'type octile'");
  if (line != "type octile") return fail(e, file, r.number(), 1, "expected 'type octile'");
  long height = 0, width = 0;
  for (const std::string_view key : {std::string_view("height"), std::string_view("width")}) {
    if (!r.next(line))
      return fail(e, file, r.number() + 1, 1, "missing '" + std::string(key) + "'");
    if (!header_value(line, key, file, r.number(), value, e)) return false;
    long v = 0;
    if (!parse_int(value, v))
      return fail(e, file, r.number(), static_cast<int>(key.size()) + 2, "not an integer");
    if (v < 1 || v > kMaxMapSide)
      return fail(e, file, r.number(), static_cast<int>(key.size()) + 2,
                  std::string(key) + " must be in 1.." + std::to_string(kMaxMapSide));
    (key == "height" ? height : width) = v;
  }
  if (!r.next(line) || line != "map") return fail(e, file, r.number(), 1, "expected 'map'");
  out.width = static_cast<int>(width);
  out.height = static_cast<int>(height);
  out.blocked.assign(static_cast<std::size_t>(width) * height, 0);
  // Every bad character and row length is reported, not just the first.
  int problems = 0;
  const auto problem = [&](int line_number, int col, std::string message) {
    if (problems == 0) {
      fail(e, file, line_number, col, std::move(message));
    } else if (problems < kMaxReportedProblems) {
      e.more.push_back({line_number, col, std::move(message)});
    } else {
      ++e.unreported;
    }
    ++problems;
  };
  e.more.clear();
  e.unreported = 0;
  for (long y = 0; y < height; ++y) {
    if (!r.next(line)) {
      problem(r.number() + 1, 1,
              "expected " + std::to_string(height) + " map rows, got " + std::to_string(y));
      break;
    }
    long x = 0;
    for (std::size_t pos = 0; pos < line.size(); ++x) {
      char32_t cp = 0;
      const bool valid = decode_utf8(line, pos, cp);
      const bool passable = valid && (cp == '.' || cp == 'G' || cp == 'S');
      const bool blocked = valid && (cp == '@' || cp == 'O' || cp == 'T' || cp == 'W');
      if (!passable && !blocked)
        problem(r.number(), static_cast<int>(x) + 1, describe_char(cp, valid));
      if (x < width) out.blocked[static_cast<std::size_t>(y) * width + x] = passable ? 0 : 1;
    }
    if (x != width)
      problem(r.number(), static_cast<int>(std::min(x, width)) + 1,
              "row has " + std::to_string(x) + " characters, expected " + std::to_string(width));
  }
  if (problems > 0) return false;
  while (r.next(line))
    if (!line.empty()) return fail(e, file, r.number(), 1, "unexpected text after the map rows");
  return true;
}

bool parse_movingai_scen(std::string_view text, std::string_view file, const MovingAiMap* map,
                         std::vector<MovingAiScenario>& out, ParseError& e) {
  LineReader r(text);
  std::string_view line;
  if (!r.next(line)) return fail(e, file, 1, 1, "empty file, expected 'version 1'");
  if (line != "version 1" && line != "version 1.0")
    return fail(e, file, r.number(), 1, "expected 'version 1'");
  out.clear();
  while (r.next(line)) {
    if (line.empty()) continue;
    if (out.size() >= kMaxScenarios)
      return fail(e, file, r.number(), 1,
                  "more than " + std::to_string(kMaxScenarios) + " scenarios");
    std::string_view fields[9];
    int cols[9];
    int count = 0;
    std::size_t pos = 0;
    while (count < 9) {
      const std::size_t tab = line.find('\t', pos);
      cols[count] = static_cast<int>(pos) + 1;
      fields[count++] = line.substr(pos, tab == std::string_view::npos ? line.npos : tab - pos);
      if (tab == std::string_view::npos) break;
      pos = tab + 1;
      if (count == 9)
        return fail(e, file, r.number(), char_column(line, pos), "more than 9 fields");
    }
    if (count != 9)
      return fail(e, file, r.number(), char_column(line, line.size()),
                  "expected 9 tab-separated fields, got " + std::to_string(count));
    for (int k = 0; k < count; ++k)
      cols[k] = char_column(line, static_cast<std::size_t>(cols[k] - 1));
    MovingAiScenario s;
    s.line = r.number();
    s.map = std::string(fields[1]);
    long ints[7];
    const int int_fields[7] = {0, 2, 3, 4, 5, 6, 7};
    for (int k = 0; k < 7; ++k) {
      const int f = int_fields[k];
      if (!parse_int(fields[f], ints[k]))
        return fail(e, file, r.number(), cols[f], "not an integer");
      if (ints[k] < 0 || ints[k] > kMaxMapSide)
        return fail(e, file, r.number(), cols[f], "out of range 0.." + std::to_string(kMaxMapSide));
    }
    if (!parse_double(fields[8], s.optimal) || s.optimal < 0)
      return fail(e, file, r.number(), cols[8], "not a non-negative number");
    s.printed_unit = printed_unit_of(fields[8]);
    s.bucket = static_cast<int>(ints[0]);
    s.map_width = static_cast<int>(ints[1]);
    s.map_height = static_cast<int>(ints[2]);
    s.start = {static_cast<int>(ints[3]), static_cast<int>(ints[4])};
    s.goal = {static_cast<int>(ints[5]), static_cast<int>(ints[6])};
    if (s.start.x >= s.map_width || s.goal.x >= s.map_width)
      return fail(e, file, r.number(), cols[s.start.x >= s.map_width ? 4 : 6], "x outside the map");
    if (s.start.y >= s.map_height || s.goal.y >= s.map_height)
      return fail(e, file, r.number(), cols[s.start.y >= s.map_height ? 5 : 7],
                  "y outside the map");
    if (map) {
      if (s.map_width != map->width || s.map_height != map->height)
        return fail(e, file, r.number(), cols[2],
                    "map size " + std::to_string(s.map_width) + "x" + std::to_string(s.map_height) +
                        " differs from the map's " + std::to_string(map->width) + "x" +
                        std::to_string(map->height));
      if (map->is_blocked(s.start.x, s.start.y))
        return fail(e, file, r.number(), cols[4], "start cell is blocked");
      if (map->is_blocked(s.goal.x, s.goal.y))
        return fail(e, file, r.number(), cols[6], "goal cell is blocked");
    }
    out.push_back(std::move(s));
  }
  // A file prints all its lengths one way: its precision is that of its most precise line (a
  // "%g"-style file prints a whole length as "12", which says nothing about the others).
  double unit = std::numeric_limits<double>::infinity();
  for (const MovingAiScenario& s : out) unit = std::min(unit, s.printed_unit);
  for (MovingAiScenario& s : out) s.printed_unit = unit;
  return true;
}

std::string format_movingai_map(const MovingAiMap& map) {
  std::string s = "type octile\nheight " + std::to_string(map.height) + "\nwidth " +
                  std::to_string(map.width) + "\nmap\n";
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) s += map.is_blocked(x, y) ? '@' : '.';
    s += '\n';
  }
  return s;
}

std::string format_movingai_scen(const std::vector<MovingAiScenario>& scenarios, int decimals) {
  std::string s = "version 1\n";
  char buf[64];
  for (const MovingAiScenario& c : scenarios) {
    if (decimals < 0) {
      std::snprintf(buf, sizeof buf, "%.17g", c.optimal);
    } else {
      std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 17), c.optimal);
    }
    s += std::to_string(c.bucket) + '\t' + c.map + '\t' + std::to_string(c.map_width) + '\t' +
         std::to_string(c.map_height) + '\t' + std::to_string(c.start.x) + '\t' +
         std::to_string(c.start.y) + '\t' + std::to_string(c.goal.x) + '\t' +
         std::to_string(c.goal.y) + '\t' + buf + '\n';
  }
  return s;
}

}  // namespace cmasim::planner::grid2d
