// cmasim view: reads a run's output folder and writes DIR/replay.html (see replay.hpp).
#include <sys/stat.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cmasim/export/base64.hpp"
#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/web/replay.hpp"
#include "replay_template.hpp"

namespace cmasim::web {

ReplayInputError::ReplayInputError(std::vector<std::string> problems)
    : std::runtime_error(problems.empty() ? "bad input" : problems.front()),
      problems_(std::move(problems)) {}

namespace {

constexpr std::size_t kMaxProblems = 20;
constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t{8} << 30;  // 8 GiB per CSV file

bool is_regular(const std::string& path, std::uintmax_t* size = nullptr) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;  // no symlinks
  if (size) *size = static_cast<std::uintmax_t>(st.st_size);
  return true;
}

template <typename T>
std::string b64(const std::vector<T>& v) {
  std::string s;
  exports::append_base64(s, reinterpret_cast<const std::uint8_t*>(v.data()), v.size() * sizeof(T));
  return s;
}

// A CSV file read row by row; problems are collected with file:line:col.
class Csv {
 public:
  Csv(std::string path, std::vector<std::string>& problems)
      : path_(std::move(path)), in_(path_, std::ios::binary), problems_(problems) {}
  bool open() const { return static_cast<bool>(in_); }
  // Reads the header; the named columns must all be present. Returns false on a problem.
  bool header(std::initializer_list<const char*> needed) {
    if (!next_line()) return problem(1, "empty file (no header)");
    fields_of(line_);
    for (std::size_t i = 0; i < fields_.size(); ++i) names_.emplace_back(fields_[i]);
    bool ok = true;
    for (const char* n : needed) {
      if (std::find(names_.begin(), names_.end(), n) == names_.end())
        ok = problem(1, std::string("missing column '") + n + "'");
    }
    return ok;
  }
  int column(const char* name) const {
    return static_cast<int>(std::find(names_.begin(), names_.end(), name) - names_.begin());
  }
  // The next row's fields; false at the end. A row with the wrong field count is a problem
  // (a truncated last line included) and is skipped.
  bool row() {
    for (;;) {
      if (!next_line()) return false;
      if (!ended_with_newline_) {
        problem(0, "truncated last line (the run did not finish writing this file)");
        return false;
      }
      fields_of(line_);
      if (fields_.size() == names_.size()) return true;
      problem(0, "expected " + std::to_string(names_.size()) + " fields, got " +
                     std::to_string(fields_.size()));
      if (problems_.size() >= kMaxProblems) return false;
    }
  }
  double number(int col) {
    const std::string_view f = fields_[static_cast<std::size_t>(col)];
    double v = 0.0;
    const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
    if (r.ec != std::errc() || r.ptr != f.data() + f.size() || !std::isfinite(v)) {
      problem(static_cast<int>(f.data() - line_.data()) + 1,
              "expected a number in column '" + names_[static_cast<std::size_t>(col)] + "', got '" +
                  std::string(f.substr(0, 40)) + "'");
      return 0.0;
    }
    return v;
  }
  std::string_view text(int col) const { return fields_[static_cast<std::size_t>(col)]; }
  bool problem(int col, const std::string& what) {
    if (problems_.size() < kMaxProblems)
      problems_.push_back(path_ + ":" + std::to_string(line_no_) + ":" +
                          std::to_string(std::max(col, 1)) + ": error: " + what);
    return false;
  }
  long line() const { return line_no_; }

 private:
  bool next_line() {
    if (!std::getline(in_, line_)) return false;
    ended_with_newline_ = !in_.eof();
    ++line_no_;
    return true;
  }
  void fields_of(const std::string& line) {
    // Fields are plain here except trajectory.csv's community, which may be quoted; only
    // numeric columns are read, so a quoted field is kept whole.
    fields_.clear();
    std::size_t start = 0;
    bool quoted = false;
    for (std::size_t i = 0; i <= line.size(); ++i) {
      if (i < line.size() && line[i] == '"') quoted = !quoted;
      if (i == line.size() || (line[i] == ',' && !quoted)) {
        fields_.emplace_back(line.data() + start, i - start);
        start = i + 1;
      }
    }
  }
  std::string path_;
  std::ifstream in_;
  std::vector<std::string>& problems_;
  std::string line_;
  bool ended_with_newline_ = true;
  long line_no_ = 0;
  std::vector<std::string> names_;
  std::vector<std::string_view> fields_;
};

std::size_t count_lines(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::size_t n = 0;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    n += static_cast<std::size_t>(std::count(buf, buf + in.gcount(), '\n'));
    if (!in) break;
  }
  return n;
}

// Rows of one body kind: per kept frame, each body's position and orientation (x,y,z,w).
struct Track {
  std::vector<float> t, pos, quat;
  int recorded_frames = 0;
};

// Reads trajectory.csv or obstacles.csv: rows grouped by time, bodies 0..n-1 in order.
void read_track(const std::string& path, const char* id_column, int bodies, double keep_every_s,
                int stride_cap, Track& out, std::vector<std::string>& problems) {
  Csv csv(path, problems);
  if (!csv.open()) {
    problems.push_back(path + ": error: cannot read it");
    return;
  }
  if (!csv.header({"t", id_column, "x", "y", "z", "qw", "qx", "qy", "qz"})) return;
  const int ct = csv.column("t"), cid = csv.column(id_column), cx = csv.column("x"),
            cy = csv.column("y"), cz = csv.column("z"), cqw = csv.column("qw"),
            cqx = csv.column("qx"), cqy = csv.column("qy"), cqz = csv.column("qz");
  double frame_t = -1.0, next_keep = -1.0;
  int expected_id = bodies;  // a new frame starts at id 0
  bool keep = false;
  int frame = -1, last_kept = -1;
  std::vector<float> last_pos(static_cast<std::size_t>(bodies) * 3),
      last_quat(static_cast<std::size_t>(bodies) * 4);
  double last_t = 0.0;
  while (csv.row()) {
    const double t = csv.number(ct);
    const double id = csv.number(cid);
    if (problems.size() >= kMaxProblems) return;
    if (expected_id == bodies) {
      if (id != 0) {
        csv.problem(0, "expected " + std::string(id_column) + " 0 to start a frame");
        return;
      }
      if (frame >= 0 && !(t > frame_t)) {
        csv.problem(1, "time goes backwards");
        return;
      }
      ++frame;
      frame_t = t;
      // Kept: the first frame, then one per 1 / rate_hz, at least stride_cap frames apart.
      keep = frame == 0 || (t + 1e-9 >= next_keep && frame - last_kept >= stride_cap);
      if (keep) {
        last_kept = frame;
        // The next one at the next multiple of 1 / rate_hz (no drift from the record rate).
        next_keep =
            keep_every_s > 0.0 ? (std::floor(t / keep_every_s + 1e-6) + 1.0) * keep_every_s : t;
        out.t.push_back(static_cast<float>(t));
      }
      expected_id = 0;
    }
    if (id != expected_id || t != frame_t) {
      csv.problem(0, "expected " + std::string(id_column) + " " + std::to_string(expected_id) +
                         " at t = " + std::to_string(frame_t));
      return;
    }
    const auto b = static_cast<std::size_t>(expected_id);
    float* p = &last_pos[b * 3];
    float* q = &last_quat[b * 4];
    p[0] = static_cast<float>(csv.number(cx));
    p[1] = static_cast<float>(csv.number(cy));
    p[2] = static_cast<float>(csv.number(cz));
    q[0] = static_cast<float>(csv.number(cqx));  // three.js order: x, y, z, w
    q[1] = static_cast<float>(csv.number(cqy));
    q[2] = static_cast<float>(csv.number(cqz));
    q[3] = static_cast<float>(csv.number(cqw));
    if (keep) {
      out.pos.insert(out.pos.end(), p, p + 3);
      out.quat.insert(out.quat.end(), q, q + 4);
    }
    last_t = t;
    ++expected_id;
  }
  if (problems.size() > 0) return;
  if (frame >= 0 && expected_id != bodies) {
    csv.problem(0, "the last frame (t = " + std::to_string(frame_t) + ") has " +
                       std::to_string(expected_id) + " of " + std::to_string(bodies) + " rows");
    return;
  }
  out.recorded_frames = frame + 1;
  // The last recorded frame is always on the page (the run's end).
  if (frame >= 0 && !keep) {
    out.t.push_back(static_cast<float>(last_t));
    out.pos.insert(out.pos.end(), last_pos.begin(), last_pos.end());
    out.quat.insert(out.quat.end(), last_quat.begin(), last_quat.end());
  }
}

}  // namespace

ReplayStats write_replay_page(const std::string& dir, const ReplayOptions& options) {
  using nlohmann::json;
  std::vector<std::string> problems;
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw ReplayInputError({dir + ": error: not a directory"});
  // DIR is where replay.html goes: checked as an output folder before anything is read (never a
  // link, however it is written: "LINK", "LINK/", "LINK/.").
  OutputDir out;
  try {
    out = OutputDir::open(dir);
  } catch (const OutputDirError& e) {
    throw ReplayInputError({dir + ": error: " + e.what()});
  }
  const std::string scene_path = dir + "/scene.json", traj_path = dir + "/trajectory.csv",
                    obst_path = dir + "/obstacles.csv", events_path = dir + "/events.csv",
                    summary_path = dir + "/summary.json";
  if (!is_regular(scene_path) || !is_regular(traj_path)) {
    std::string why = dir + ": error: no run here (missing ";
    why += !is_regular(scene_path) ? "scene.json" : "trajectory.csv";
    if (is_regular(traj_path + ".partial"))
      why += "; trajectory.csv.partial: the run was killed before it ended";
    throw ReplayInputError({why + "); run `cmasim run --out " + dir + "` first"});
  }
  for (const std::string& p : {obst_path, events_path}) {
    if (!is_regular(p)) problems.push_back(p + ": error: missing");
  }
  std::uintmax_t size = 0;
  for (const std::string& p : {traj_path, obst_path, events_path}) {
    if (is_regular(p, &size) && size > kMaxInputBytes)
      problems.push_back(p + ": error: larger than 8 GiB");
  }
  if (!problems.empty()) throw ReplayInputError(problems);

  json scene;
  {
    std::uintmax_t scene_bytes = 0;
    is_regular(scene_path, &scene_bytes);
    if (scene_bytes > (std::uintmax_t{1} << 30))
      throw ReplayInputError({scene_path + ": error: larger than 1 GiB"});
    std::ifstream in(scene_path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    scene = json::parse(ss.str(), nullptr, false);
    if (scene.is_discarded() || !scene.is_object() || scene.value("format", "") != "cmasim-scene")
      throw ReplayInputError({scene_path + ":1:1: error: not a cmasim scene file (truncated?)"});
  }
  int nd = 0, no = 0;
  try {
    nd = static_cast<int>(scene.at("drones").size());
    no = static_cast<int>(scene.at("obstacles").size());
    (void)scene.at("arena").at("size").at(2).get<double>();
  } catch (const json::exception& e) {
    throw ReplayInputError({scene_path + ":1:1: error: " + e.what()});
  }

  // How many frames to keep: at most rate_hz per second, and at most max_samples numbers.
  const std::size_t bodies = static_cast<std::size_t>(nd + no);
  const std::size_t rows = count_lines(nd > 0 ? traj_path : obst_path);
  const std::size_t frames_est =
      rows / std::max<std::size_t>(1, static_cast<std::size_t>(nd > 0 ? nd : std::max(no, 1)));
  const std::size_t per_frame = std::max<std::size_t>(1, bodies * 7);
  const int stride_cap = static_cast<int>(std::max<std::size_t>(
      1, (frames_est * per_frame + options.max_samples - 1) / options.max_samples));
  const double keep_every = options.rate_hz > 0.0 ? 1.0 / options.rate_hz : 0.0;

  Track drones, obstacles;
  if (nd > 0) read_track(traj_path, "drone", nd, keep_every, stride_cap, drones, problems);
  if (no > 0) read_track(obst_path, "obstacle", no, keep_every, stride_cap, obstacles, problems);
  if (nd > 0 && no > 0 && problems.empty()) {
    if (drones.t != obstacles.t || drones.recorded_frames != obstacles.recorded_frames)
      problems.push_back(obst_path + ": error: its frames differ from trajectory.csv's (" +
                         std::to_string(obstacles.recorded_frames) + " vs " +
                         std::to_string(drones.recorded_frames) + ")");
  }
  const Track& clock = nd > 0 ? drones : obstacles;
  if (problems.empty() && clock.t.empty()) problems.push_back(traj_path + ": error: no frames");

  static constexpr const char* kKinds[] = {"drone-obstacle", "drone-drone", "drone-arena",
                                           "obstacle-obstacle", "obstacle-arena"};
  std::vector<float> events;
  {
    Csv csv(events_path, problems);
    if (csv.header({"t", "kind", "a", "b"})) {
      const int ct = csv.column("t"), ck = csv.column("kind"), ca = csv.column("a"),
                cb = csv.column("b");
      while (csv.row()) {
        const std::string_view kind = csv.text(ck);
        const auto k = static_cast<std::size_t>(
            std::find(std::begin(kKinds), std::end(kKinds), kind) - std::begin(kKinds));
        if (k == std::size(kKinds)) {
          csv.problem(0, "unknown contact kind '" + std::string(kind.substr(0, 40)) + "'");
          continue;
        }
        events.push_back(static_cast<float>(csv.number(ct)));
        events.push_back(static_cast<float>(k));
        events.push_back(static_cast<float>(csv.number(ca)));
        events.push_back(static_cast<float>(csv.number(cb)));
      }
    }
  }
  if (!problems.empty()) throw ReplayInputError(problems);

  std::string outcome = "outcome unknown (no summary.json)";
  if (is_regular(summary_path, &size) && size < (1u << 28)) {
    std::ifstream in(summary_path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const json s = json::parse(ss.str(), nullptr, false);
    if (s.is_object() && s.contains("outcome") && s["outcome"].is_string())
      outcome = s["outcome"].get<std::string>();
  }

  json d;
  d["format"] = "cmasim-replay";
  d["version"] = 1;
  d["world"] = scene.value("world", "");
  d["seed"] = scene.value("seed", std::uint64_t{0});
  d["outcome"] = outcome;
  d["arena"] = scene["arena"]["size"];
  json planners = json::array();
  json communities = json::array();
  for (const json& c : scene.value("communities", json::array())) {
    communities.push_back(
        {{"name", c.value("name", "")}, {"color", c.value("color", json::array({0.5, 0.5, 0.5}))}});
    const std::string p = c.value("planner", "");
    if (std::find(planners.begin(), planners.end(), p) == planners.end()) planners.push_back(p);
  }
  d["communities"] = communities;
  d["planners"] = planners;
  json dr = json::array();
  for (const json& x : scene["drones"])
    dr.push_back({{"community", x.value("community", 0)}, {"radius", x.value("radius", 0.1)}});
  d["drones"] = dr;
  d["obstacles"] = scene["obstacles"];
  json meshes = json::array();
  for (const json& m : scene.value("meshes", json::array())) {
    std::vector<float> v;
    std::vector<std::uint32_t> t;
    for (const json& x : m.value("vertices", json::array())) v.push_back(x.get<float>());
    for (const json& x : m.value("triangles", json::array())) t.push_back(x.get<std::uint32_t>());
    meshes.push_back({{"vertices", b64(v)}, {"triangles", b64(t)}});
  }
  d["meshes"] = meshes;
  d["times"] = b64(clock.t);
  d["drone_pos"] = b64(drones.pos);
  d["drone_quat"] = b64(drones.quat);
  d["obstacle_pos"] = b64(obstacles.pos);
  d["obstacle_quat"] = b64(obstacles.quat);
  d["events"] = b64(events);
  std::string payload = d.dump();
  // '<' only occurs inside JSON strings, where \u003c means the same: no "</script>" can end
  // the data block early, whatever a world's name says.
  std::string safe;
  safe.reserve(payload.size());
  for (char c : payload) {
    if (c == '<')
      safe += "\\u003c";
    else
      safe += c;
  }

  const std::string_view page = replay_template();
  const std::string_view marker = "/*CMASIM_RUN_DATA*/";
  const std::size_t at = page.find(marker);
  std::string html;
  html.reserve(page.size() + safe.size());
  html.append(page.substr(0, at)).append(safe).append(page.substr(at + marker.size()));

  ReplayStats stats;
  stats.path = dir + "/replay.html";
  try {
    out.write_atomically("replay.html", html);
  } catch (const std::exception& e) {
    throw ReplayInputError({stats.path + ": error: " + e.what()});
  }
  stats.bytes = html.size();
  stats.frames = static_cast<int>(clock.t.size());
  stats.recorded_frames = clock.recorded_frames;
  stats.drones = nd;
  stats.obstacles = no;
  stats.contacts = static_cast<int>(events.size() / 4);
  return stats;
}

}  // namespace cmasim::web
