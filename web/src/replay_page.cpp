// cmasim view: reads a run's output folder and writes DIR/replay.html (see replay.hpp).
#include <sys/stat.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "cmasim/export/base64.hpp"
#include "cmasim/export/scene_file.hpp"
#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/web/replay.hpp"
#include "input_file.hpp"
#include "printable.hpp"
#include "recorded_tracks.hpp"
#include "replay_template.hpp"
#include "scene_json.hpp"

namespace cmasim::web {

ReplayInputError::ReplayInputError(std::vector<std::string> problems)
    : std::runtime_error(problems.empty() ? "bad input" : problems.front()),
      problems_(std::move(problems)) {}

namespace {

static_assert(kSceneVersion == exports::kSceneFormatVersion,
              "scene_json.cpp reads another scene.json than export/ writes");

// Bounds on the input files, before anything is read (docs/replay.md).
constexpr std::uint64_t kMaxTrackBytes = std::uint64_t{8} << 30;  // trajectory, obstacles CSV
constexpr std::uint64_t kMaxSummaryBytes = std::uint64_t{1} << 20;
// The longest events.csv row a run writes: t (at most 13 integer digits, 9 decimals), the
// longest kind, two indices of at most 6 digits, 3 commas and a newline.
constexpr std::uint64_t kMaxEventRowBytes = 24 + 17 + 2 * 6 + 4;
// scene.json: 16 bytes per value of its bound of values (twice the page's budget): 256 MiB by
// default. A run's mesh coordinates take about 20 bytes each, its other values far fewer.
constexpr std::uint64_t kSceneBytesPerValue = 16;

template <typename T>
std::string b64(const std::vector<T>& v) {
  std::string s;
  exports::append_base64(s, reinterpret_cast<const std::uint8_t*>(v.data()), v.size() * sizeof(T));
  return s;
}

[[noreturn]] void refuse(std::vector<std::string> problems) {
  throw ReplayInputError(std::move(problems));
}

// Opens one input, or adds its problem.
std::unique_ptr<ByteReader> open_or_note(const std::string& path, std::uint64_t max_bytes,
                                         std::vector<std::string>& problems,
                                         const std::string& bound = "docs/replay.md") {
  std::string problem;
  auto in = open_input(path, max_bytes, problem, bound);
  if (!in) problems.push_back(problem);
  return in;
}

}  // namespace

ReplayStats write_replay_page(const std::string& dir, const ReplayOptions& options) {
  using nlohmann::json;
  std::vector<std::string> problems;
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    refuse({dir + ": error: not a directory"});
  // DIR is where replay.html goes: checked as an output folder before anything is read (never a
  // link, however it is written: "LINK", "LINK/", "LINK/.").
  OutputDir out;
  try {
    out = OutputDir::open(dir);
  } catch (const OutputDirError& e) {
    refuse({dir + ": error: " + e.what()});
  }
  const std::string scene_path = dir + "/scene.json", traj_path = dir + "/trajectory.csv",
                    obst_path = dir + "/obstacles.csv", events_path = dir + "/events.csv",
                    summary_path = dir + "/summary.json";
  const std::string scene_is = what_is_there(scene_path), traj_is = what_is_there(traj_path);
  if (scene_is == "missing" || traj_is == "missing") {
    std::string why = dir + ": error: no run here (missing ";
    why += scene_is == "missing" ? "scene.json" : "trajectory.csv";
    if (what_is_there(traj_path + ".partial").empty())
      why += "; trajectory.csv.partial: the run was killed before it ended";
    refuse({why + "); run `cmasim run --out " + dir + "` first"});
  }
  // Every input that is there but is not a file is named with what it is, all at once.
  for (const std::string& p : {scene_path, traj_path, obst_path, events_path}) {
    const std::string is = what_is_there(p);
    if (!is.empty()) problems.push_back(p + ": error: " + is);
  }
  if (!problems.empty()) refuse(problems);

  // scene.json: bounded by its values (and so its bytes) before it is read.
  const std::size_t budget = options.max_samples;
  const std::size_t max_scene_values = 2 * budget;
  Scene scene;
  {
    auto in = open_or_note(scene_path, max_scene_values * kSceneBytesPerValue, problems);
    if (!in || !read_scene(*in, scene_path, max_scene_values, scene, problems)) refuse(problems);
  }
  const int nd = static_cast<int>(scene.drones.size()),
            no = static_cast<int>(scene.obstacles.size());
  // The page's budget of numbers: the scene's, then the contacts' (all of them), then the frames
  // (thinned to fit). Each frame holds its time and 7 numbers per body; at least the first and
  // the last frame must fit.
  const std::size_t per_frame = 1 + 7 * static_cast<std::size_t>(nd + no);
  const std::size_t fixed = scene.page_numbers();
  if (fixed + 3 * per_frame > budget)
    refuse({scene_path + ": error: its scene (" + std::to_string(fixed) + " numbers: meshes, " +
            std::to_string(nd) + " drones, " + std::to_string(no) +
            " obstacles) and three frames (" + std::to_string(3 * per_frame) +
            ") are more than a replay page holds (" + std::to_string(budget) +
            " numbers; docs/replay.md)"});
  // Time runs from 0 to the duration (a recorded t is rounded to 9 decimals at most).
  const double max_time = scene.duration + 1.0;

  std::vector<float> events;
  {
    const std::size_t max_events = (budget - fixed - 3 * per_frame) / 4;
    auto in = open_or_note(events_path, 4096 + max_events * kMaxEventRowBytes, problems,
                           "the page holds " + std::to_string(max_events) +
                               " contacts beside this scene, and contacts are never dropped; "
                               "docs/replay.md");
    if (in) read_events(*in, events_path, nd, no, max_time, max_events, events, problems);
  }
  if (!problems.empty()) refuse(problems);

  // How many frames to keep: at most rate_hz per second, and at most the budget left.
  const std::size_t max_frames = (budget - fixed - events.size()) / per_frame;
  const std::string& clock_path = nd > 0 ? traj_path : obst_path;
  std::size_t rows = 0;
  {
    auto in = open_or_note(clock_path, kMaxTrackBytes, problems);
    if (!in) refuse(problems);
    rows = count_lines(*in);
  }
  const std::size_t frames_est = rows / static_cast<std::size_t>(std::max(1, nd > 0 ? nd : no));
  TrackPlan plan;
  plan.keep_every_s = options.rate_hz > 0.0 ? 1.0 / options.rate_hz : 0.0;
  plan.stride =
      static_cast<int>(std::max<std::size_t>(1, (frames_est + max_frames - 3) / (max_frames - 2)));
  plan.max_frames = max_frames;
  plan.max_time = max_time;

  Track drones, obstacles;
  const auto track = [&](const std::string& path, const char* id, int bodies, Track& out) {
    auto in = open_or_note(path, kMaxTrackBytes, problems);
    plan.bodies = bodies;
    if (in) read_track(*in, path, id, plan, out, problems);
  };
  if (nd > 0) track(traj_path, "drone", nd, drones);
  if (no > 0) track(obst_path, "obstacle", no, obstacles);
  if (nd > 0 && no > 0 && problems.empty()) {
    if (drones.t != obstacles.t || drones.recorded_frames != obstacles.recorded_frames)
      problems.push_back(obst_path + ": error: its frames differ from trajectory.csv's (" +
                         std::to_string(obstacles.recorded_frames) + " vs " +
                         std::to_string(drones.recorded_frames) + ")");
  }
  const Track& clock = nd > 0 ? drones : obstacles;
  if (problems.empty() && clock.t.empty())
    problems.push_back(clock_path + ":1:1: error: no frames");
  if (!problems.empty()) refuse(problems);

  // summary.json is optional (a killed run has none); one that is there must be a file.
  std::string outcome = "outcome unknown (no summary.json)";
  if (what_is_there(summary_path) != "missing") {
    auto in = open_or_note(summary_path, kMaxSummaryBytes, problems);
    if (!in) refuse(problems);
    std::string text;
    for (int c = in->peek(); c >= 0; c = in->peek()) {
      text += static_cast<char>(c);
      in->advance();
    }
    const json s = json::parse(text, nullptr, false);
    if (s.is_object() && s.contains("outcome") && s["outcome"].is_string())
      outcome = printable(s["outcome"].get<std::string>(), 200);
  }

  json d;
  d["format"] = "cmasim-replay";
  d["version"] = 1;
  d["world"] = scene.world;
  d["seed"] = scene.seed;
  d["outcome"] = outcome;
  d["arena"] = scene.arena;
  d["recorded_frames"] = clock.recorded_frames;
  d["rate"] = options.rate_hz;
  d["stride"] = plan.stride;
  json planners = json::array();
  json communities = json::array();
  for (const SceneCommunity& c : scene.communities) {
    communities.push_back({{"name", c.name}, {"color", c.color}});
    if (std::find(planners.begin(), planners.end(), c.planner) == planners.end())
      planners.push_back(c.planner);
  }
  d["communities"] = communities;
  d["planners"] = planners;
  json dr = json::array();
  for (const SceneDrone& x : scene.drones)
    dr.push_back({{"community", x.community}, {"radius", x.radius}});
  d["drones"] = dr;
  json obs = json::array();
  for (const SceneObstacle& o : scene.obstacles) {
    json e = {{"shape", o.shape}, {"static", o.is_static}};
    if (o.shape == "sphere" || o.shape == "cylinder") e["radius"] = o.radius;
    if (o.shape == "cylinder") e["height"] = o.height;
    if (o.shape == "box") e["size"] = o.size;
    if (o.shape == "mesh") e["mesh"] = o.mesh;
    obs.push_back(e);
  }
  d["obstacles"] = obs;
  json meshes = json::array();
  for (const SceneMesh& m : scene.meshes)
    meshes.push_back({{"vertices", b64(m.vertices)}, {"triangles", b64(m.triangles)}});
  d["meshes"] = meshes;
  d["times"] = b64(clock.t);
  d["drone_pos"] = b64(drones.pos);
  d["drone_quat"] = b64(drones.quat);
  d["obstacle_pos"] = b64(obstacles.pos);
  d["obstacle_quat"] = b64(obstacles.quat);
  d["events"] = b64(events);
  // Names are whatever the world said: bytes that are not UTF-8 become U+FFFD (dump would
  // throw), control bytes are escaped by dump.
  std::string payload = d.dump(-1, ' ', false, json::error_handler_t::replace);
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
