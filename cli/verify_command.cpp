// `cmasim verify`: the paper's numerical verification (Section 2.4) and its extensions: every
// static planner on seeded random fields, Fig. 4's single-obstacle optimization, and Moving AI
// grid benchmarks. The protocol lives in cmasim_planner (planner/verify); this file parses
// arguments, prints progress and writes the CSV, Markdown and PNG files atomically.
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "arg_checks.hpp"
#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/planner/grid2d/movingai.hpp"
#include "cmasim/planner/verify/movingai_run.hpp"
#include "cmasim/planner/verify/statistics.hpp"
#include "cmasim/render/png_io.hpp"
#include "cmasim/render/render_error.hpp"
#include "commands.hpp"
#include "output_guard.hpp"
#include "verify_perception.hpp"
#include "verify_plot.hpp"

namespace cmasim::cli {
namespace {

namespace v = planner::verify;
namespace g2 = planner::grid2d;

constexpr std::uintmax_t kMaxInputBytes = 256u << 20;  // bound before reading a map or scen

struct VerifyArgs {
  std::string out = "out/verify";
  std::string preset = "paper";
  std::string obstacles, size, pairs;
  int placements = -1, trials = -1, arc_segments = -1;
  double clearance = -1, cell = -1, jitter = -1, cma_rate = -1;
  std::uint64_t seed = 1;
  std::string seed_text = "1";  // --seed, checked by parse_seed
  bool figure4 = false;
  bool check = false;
  bool force = false;
  std::string map, scen;
  bool no_cma = false;
  double map_cell = -1;
  std::string cma_variant = "cma";
  int jobs = 0;                     // --jobs: Moving AI scenarios run at once (0: every core)
  PerceptionFigureArgs perception;  // --figure11, --figure12 (verify_perception.cpp)
};

// Through the output folder's fd: exclusive .tmp, no link followed, renamed when whole.
bool write_text(const std::string& path, const std::string& text, std::string& error) {
  try {
    write_file_atomically(path, text);
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }
  return true;
}

// render::write_png throws; the figures fail like the text files, with a message.
bool write_png_file(const std::string& path, const render::RgbaImage& image, std::string& error) {
  try {
    render::write_png(path, image, render::kPlotPng);
  } catch (const render::RenderError& e) {
    error = e.what();
    return false;
  }
  return true;
}

bool read_bounded(const std::string& path, std::string& text, std::string& error) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) {
    error = path + ":1:1: error: cannot read file: " + ec.message();
    return false;
  }
  if (size > kMaxInputBytes) {
    error = path + ":1:1: error: file larger than " + std::to_string(kMaxInputBytes >> 20) + " MiB";
    return false;
  }
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  if (!f) {
    error = path + ":1:1: error: cannot read file";
    return false;
  }
  text = ss.str();
  return true;
}

// "N" or "A..B": finite numbers, the whole text (no NaN, no "5abc", no leading blanks).
bool parse_range(const std::string& s, double& lo, double& hi) {
  const auto number = [](std::string_view t, double& v) {
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    return !t.empty() && ec == std::errc() && end == t.data() + t.size() && std::isfinite(v);
  };
  const std::size_t dots = s.find("..");
  if (dots == std::string::npos) return number(s, lo) && number(s, hi);
  const std::string_view all(s);
  return number(all.substr(0, dots), lo) && number(all.substr(dots + 2), hi) && lo <= hi;
}

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string range_cells(const v::Range& r, const char* f) {
  if (r.count == 0) return "– | – | –";
  return fmt(f, r.mean) + " | " + fmt(f, r.min) + " | " + fmt(f, r.max);
}

std::string settings_text(const v::ProtocolOptions& o, std::string_view preset) {
  std::ostringstream s;
  s << "- preset `" << preset << "`: field " << o.field_width << " x " << o.field_height << " cm, "
    << o.min_obstacles << ".." << o.max_obstacles << " square obstacles of side " << o.size_min
    << (o.size_max > o.size_min ? ".." + fmt("%g", o.size_max) : std::string()) << " cm, "
    << o.placements << " placements x " << o.trials << " trials, seed " << o.seed
    << "\n- start/goal: "
    << (o.pairs == v::PairMode::Crossing
            ? "left-to-right crossing at mid-height, " + fmt("%g", o.margin) +
                  " cm from the side walls; trials > 0 shift the line's height by up to +-" +
                  fmt("%g", o.jitter) + " cm"
            : std::string("random pairs, at least ") + fmt("%g", o.min_pair_distance) + " cm apart")
    << "\n- clearance (vehicle radius) " << o.clearance << " cm for every planner; grid cell "
    << o.cell << " cm; corners grown with " << o.arc_segments
    << " tangent edges per quarter arc (at most "
    << fmt("%.4f", g2::arc_overshoot(o.clearance, o.arc_segments))
    << " cm outside the exact rounded square)\n"
    << "- CMA: kinematic planar mode at 1 cm = 0.1 m with the planner's defaults (vmax 1 m/s, "
       "48 Hz), arrival within "
    << o.tolerance << " cm, given up after " << o.time_factor << "x the straight-line time\n";
  return s.str();
}

std::string summary_table(const std::vector<v::Summary>& summaries) {
  std::ostringstream s;
  s << "| obstacles | planner | reached | stalled | contact | mean [cm] | min | max | vs A* mean "
       "[%] | min | max | vs optimum mean [%] | min | max |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const v::Summary& x : summaries) {
    s << "| " << x.obstacles << " | " << v::to_string(x.method) << " | " << x.reached << "/"
      << x.runs << " | " << x.stalled << " | " << x.with_contact << " | "
      << range_cells(x.length, "%.2f") << " | " << range_cells(x.vs_astar, "%+.2f") << " | "
      << range_cells(x.vs_optimum, "%+.2f") << " |\n";
  }
  return s.str();
}

struct Acceptance {
  std::string text;
  bool pass = true;
};

Acceptance acceptance(const std::vector<v::Summary>& summaries, int violations) {
  Acceptance a;
  std::ostringstream s;
  for (const v::Method m : {v::Method::Cma, v::Method::CmaPaper}) {
    bool band = true, success = true, goal = true;
    double worst = -INFINITY, worst_mean = -INFINITY;
    for (const v::Summary& x : summaries) {
      if (x.method != m) continue;
      success &= x.reached == x.runs;
      band &= x.vs_astar.count > 0 && x.vs_astar.mean >= -0.5 && x.vs_astar.mean <= 1.5;
      worst = std::max(worst, x.vs_optimum.count ? x.vs_optimum.max : INFINITY);
      worst_mean = std::max(worst_mean, x.vs_optimum.count ? x.vs_optimum.mean : INFINITY);
    }
    goal = worst_mean <= 2.0 && worst <= 5.0;
    s << "- `" << v::to_string(m) << "`: mean deviation from A* within -0.5% .. +1.5% at every "
      << "obstacle count: " << (band ? "yes" : "NO")
      << "; 100% success: " << (success ? "yes" : "NO") << "; above the optimum: worst mean "
      << fmt("%+.2f", worst_mean) << "%, worst run " << fmt("%+.2f", worst) << "%";
    if (m == v::Method::Cma) {
      s << " (goal <= +2% / <= +5%: " << (goal ? "met" : "NOT met") << ")";
      a.pass &= goal;
    }
    s << "\n";
    a.pass &= band && success;
  }
  s << "- ordering optimum <= Theta* <= A* (1e-9 cm): " << violations << " violations\n";
  a.pass &= violations == 0;
  a.text = s.str();
  return a;
}

std::string csv_rows(const std::vector<v::InstanceResult>& results) {
  std::ostringstream s;
  // Lengths in cm; a run that never arrived has no length (empty field).
  s << "obstacles,placement,trial,planner,length,reached,ticks,stall_ticks,contact_ticks,"
       "start_x_cm,start_y_cm,goal_x_cm,goal_y_cm\n";
  char buf[256];
  for (const v::InstanceResult& r : results) {
    for (const v::MethodResult& m : r.methods) {
      const std::string length = m.reached ? fmt("%.6f", m.length) : std::string();
      std::snprintf(buf, sizeof buf, "%d,%d,%d,%s,%s,%d,%d,%d,%d,%.3f,%.3f,%.3f,%.3f\n",
                    r.instance.obstacles, r.instance.placement, r.instance.trial,
                    std::string(v::to_string(m.method)).c_str(), length.c_str(), m.reached ? 1 : 0,
                    m.ticks, m.stall_ticks, m.contact_ticks, r.instance.start_F.x(),
                    r.instance.start_F.y(), r.instance.goal_F.x(), r.instance.goal_F.y());
      s << buf;
    }
  }
  return s.str();
}

bool apply_preset(const VerifyArgs& a, v::ProtocolOptions& o, std::string& error) {
  if (a.preset == "hard") {
    o.min_obstacles = o.max_obstacles = 20;
    o.size_min = 10;
    o.size_max = 60;
  } else if (a.preset != "paper") {
    error = "--preset must be paper or hard";
    return false;
  }
  double lo = 0, hi = 0;
  if (!a.obstacles.empty()) {
    if (!parse_range(a.obstacles, lo, hi) || lo != std::floor(lo) || hi != std::floor(hi)) {
      error = "--obstacles expects N or A..B (whole numbers)";
      return false;
    }
    o.min_obstacles = static_cast<int>(lo);
    o.max_obstacles = static_cast<int>(hi);
  }
  if (!a.size.empty()) {
    if (!parse_range(a.size, lo, hi)) {
      error = "--size expects S or A..B [cm]";
      return false;
    }
    o.size_min = lo;
    o.size_max = hi;
  }
  if (!a.pairs.empty()) {
    if (a.pairs == "crossing") {
      o.pairs = v::PairMode::Crossing;
    } else if (a.pairs == "random") {
      o.pairs = v::PairMode::Random;
    } else {
      error = "--pairs must be crossing or random";
      return false;
    }
  }
  if (a.placements >= 0) o.placements = a.placements;
  if (a.trials >= 0) o.trials = a.trials;
  if (a.arc_segments >= 0) o.arc_segments = a.arc_segments;
  if (a.clearance >= 0) o.clearance = a.clearance;
  if (a.cell >= 0) o.cell = a.cell;
  if (a.jitter >= 0) o.jitter = a.jitter;
  if (a.cma_rate >= 0) o.cma_rate = a.cma_rate;
  o.seed = a.seed;
  error = v::check_options(o);
  return error.empty();
}

// "paper: 1..4 obstacles of 5 cm, crossing" (the preset plus what the run actually used).
std::string study_title(const VerifyArgs& a, const v::ProtocolOptions& o) {
  std::string t = a.preset + ": " + std::to_string(o.min_obstacles);
  if (o.max_obstacles > o.min_obstacles) t += ".." + std::to_string(o.max_obstacles);
  t += " obstacles of " + fmt("%g", o.size_min);
  if (o.size_max > o.size_min) t += ".." + fmt("%g", o.size_max);
  return t + " cm, " + (o.pairs == v::PairMode::Crossing ? "crossing" : "random pairs");
}

int run_study(const VerifyArgs& a, const v::ProtocolOptions& o) {
  const std::vector<v::Instance> instances =
      v::generate_instances(o, v::cma_config(v::Method::Cma, o));
  std::vector<v::InstanceResult> results;
  results.reserve(instances.size());
  for (std::size_t i = 0; i < instances.size(); ++i) {
    results.push_back(v::run_instance(instances[i], o, false));
    if (i + 1 == instances.size() || instances[i + 1].obstacles != instances[i].obstacles)
      std::cerr << "verify: " << instances[i].obstacles << " obstacle(s) done, " << i + 1 << "/"
                << instances.size() << " instances\n";
  }
  const std::vector<v::Summary> summaries = v::summarize(results);
  const int violations = v::ordering_violations(results, 1e-9);
  const Acceptance acc = acceptance(summaries, violations);

  // The example: the instance whose optimum detours most from the straight line.
  std::size_t best = 0;
  double best_detour = -1;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const double d = results[i].get(v::Method::Optimum).length -
                     (results[i].instance.goal_F - results[i].instance.start_F).norm();
    if (d > best_detour) best_detour = d, best = i;
  }
  std::string error;
  std::ostringstream md;
  md << "# cmasim verify: " << study_title(a, o) << "\n\n"
     << settings_text(o, a.preset)
     << "\nLengths over the runs that arrived; deviations per instance, (L - L_ref) / L_ref.\n\n"
     << summary_table(summaries) << "\n## Acceptance\n\n"
     << acc.text;
  OutputDir::open(a.out);  // the folder's last component never a link (docs/security.md)
  bool ok = write_text(a.out + "/verify.csv", csv_rows(results), error) &&
            write_text(a.out + "/verify.md", md.str(), error) &&
            write_png_file(a.out + "/verify.png",
                           verify_figure(summaries, "cmasim verify: " + study_title(a, o)), error);
  if (ok && !results.empty()) {
    const v::InstanceResult ex = v::run_instance(results[best].instance, o, true);
    char title[128];
    std::snprintf(title, sizeof title, "%d obstacles, placement %d, trial %d",
                  ex.instance.obstacles, ex.instance.placement, ex.instance.trial);
    ok = write_png_file(
        a.out + "/example.png",
        field_figure({{&ex, title}}, o, {v::kAllMethods.begin(), v::kAllMethods.end()}), error);
  }
  if (!ok) {
    std::cerr << "cmasim verify: " << error << "\n";
    return kExitFailure;
  }
  std::cout << summary_table(summaries) << "\n"
            << acc.text << "wrote " << a.out << "/verify.csv, verify.md, verify.png, example.png\n";
  return a.check && !acc.pass ? kExitFailure : kExitOk;
}

int run_figure4(const VerifyArgs& a, const v::ProtocolOptions& o) {
  const v::Instance inst = v::figure4_instance(o, o.size_min);
  // The planner's rate sets the step per tick (vmax / rate); the paper does not give its step,
  // so the reduction is measured at the default 48 Hz and at coarser steps.
  const double default_rate = v::cma_config(v::Method::Cma, o).rate;
  const std::vector<double> rates = o.cma_rate > 0 ? std::vector<double>{o.cma_rate}
                                                   : std::vector<double>{default_rate, 12.0, 4.8};
  std::vector<v::InstanceResult> runs;
  for (const double rate : rates) {
    v::ProtocolOptions oo = o;
    oo.cma_rate = rate;
    runs.push_back(v::run_instance(inst, oo, true));
  }
  const v::InstanceResult& r = runs.front();
  std::ostringstream md;
  md << "# cmasim verify --figure4\n\nOne " << o.size_min << " cm square on the crossing line ("
     << "1 cm off-centre), start (" << inst.start_F.x() << ", " << inst.start_F.y() << "), goal ("
     << inst.goal_F.x() << ", " << inst.goal_F.y() << ") cm; clearance " << o.clearance
     << " cm. A* " << fmt("%.2f", r.get(v::Method::AStar).length) << " cm, Theta* "
     << fmt("%.2f", r.get(v::Method::ThetaStar).length) << " cm, optimum "
     << fmt("%.2f", r.get(v::Method::Optimum).length) << " cm.\n\n"
     << "Reduction = (raw - optimized) / raw, raw = interpolation and Bezier off; the paper "
        "reports 56%.\n\n"
     << "| CMA rate [Hz] | step [cm] | cma-paper raw | cma-paper | reduction | cma raw | cma | "
        "reduction |\n|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto cell = [&](v::Method m) {
      const v::MethodResult& x = runs[i].get(m);
      return x.reached ? fmt("%.2f", x.length) : std::string("no arrival");
    };
    const auto reduction = [&](v::Method raw, v::Method opt) {
      const v::MethodResult &x = runs[i].get(raw), &y = runs[i].get(opt);
      return x.reached && y.reached ? fmt("%.1f%%", 100.0 * (x.length - y.length) / x.length)
                                    : std::string("–");
    };
    const double step_cm = v::cma_config(v::Method::Cma, o).vmax / rates[i] * 10.0;
    md << "| " << fmt("%g", rates[i]) << " | " << fmt("%.2f", step_cm) << " | "
       << cell(v::Method::CmaPaperRaw) << " | " << cell(v::Method::CmaPaper) << " | "
       << reduction(v::Method::CmaPaperRaw, v::Method::CmaPaper) << " | " << cell(v::Method::CmaRaw)
       << " | " << cell(v::Method::Cma) << " | " << reduction(v::Method::CmaRaw, v::Method::Cma)
       << " |\n";
  }
  const std::vector<v::Method> drawn = {v::Method::CmaPaperRaw, v::Method::CmaPaper,
                                        v::Method::CmaRaw, v::Method::Cma, v::Method::Optimum};
  const v::Vec2 mid = 0.5 * (inst.start_F + inst.goal_F);
  const v::Vec2 zlo = mid - v::Vec2(50, 20), zhi = mid + v::Vec2(50, 20);
  std::vector<FieldPanel> panels = {{&r, "Fig. 4: optimizations off (dashed) and on"}};
  for (std::size_t i = 0; i < runs.size(); ++i)
    panels.push_back({&runs[i],
                      "zoom, CMA at " + fmt("%g", rates[i]) + " Hz (" +
                          fmt("%.2f", v::cma_config(v::Method::Cma, o).vmax / rates[i] * 10.0) +
                          " cm per tick)",
                      zlo, zhi});
  std::string error;
  OutputDir::open(a.out);  // the folder's last component never a link (docs/security.md)
  const bool ok = write_text(a.out + "/figure4.md", md.str(), error) &&
                  write_png_file(a.out + "/figure4.png", field_figure(panels, o, drawn), error);
  if (!ok) {
    std::cerr << "cmasim verify: " << error << "\n";
    return kExitFailure;
  }
  std::cout << md.str() << "wrote " << a.out << "/figure4.md, figure4.png\n";
  return kExitOk;
}

// Progress on stderr: rewritten in place on a terminal; otherwise one line per tenth, so a log
// gets at most ten lines.
class Progress {
 public:
  explicit Progress(std::string what) : what_(std::move(what)), tty_(isatty(STDERR_FILENO) != 0) {}
  void operator()(int done, int total) {
    if (tty_) {
      std::fprintf(stderr, "\rverify: %s %d/%d", what_.c_str(), done, total);
      if (done == total) std::fputc('\n', stderr);
      std::fflush(stderr);
      return;
    }
    const int tenth = total > 0 ? static_cast<int>(10L * done / total) : 10;
    if (tenth > last_tenth_) {
      last_tenth_ = tenth;
      std::fprintf(stderr, "verify: %s %d/%d\n", what_.c_str(), done, total);
    }
  }

 private:
  std::string what_;
  bool tty_;
  int last_tenth_ = 0;
};

int run_movingai_files(const VerifyArgs& a, const v::ProtocolOptions& o) {
  std::string map_text, scen_text, error;
  if (!read_bounded(a.map, map_text, error) || !read_bounded(a.scen, scen_text, error)) {
    std::cerr << error << "\n";
    return kExitBadInput;
  }
  g2::MovingAiMap map;
  std::vector<g2::MovingAiScenario> scen;
  g2::ParseError pe;
  if (!g2::parse_movingai_map(map_text, a.map, map, pe) ||
      !g2::parse_movingai_scen(scen_text, a.scen, &map, scen, pe)) {
    std::cerr << pe.format() << "\n";
    return kExitBadInput;
  }
  v::MovingAiRunOptions run;
  run.with_cma = !a.no_cma;
  run.cma_method = a.cma_variant == "cma-paper" ? v::Method::CmaPaper : v::Method::Cma;
  if (a.map_cell > 0) run.grid.cell_m = a.map_cell;
  run.jobs =
      a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::cerr << "verify: " << scen.size() << " scenarios on a " << map.width << "x" << map.height
            << " map\n";
  Progress progress("scenarios");
  run.progress = std::ref(progress);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<v::MovingAiOutcome> out = v::run_movingai(map, scen, o, run);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const v::MovingAiSummary s = v::summarize_movingai(out);
  std::ostringstream csv, md;
  csv << "line,start_x,start_y,goal_x,goal_y,optimal,tolerance,astar,astar_matches,thetastar,"
         "cma_end,cma_reached,cma_length,cma_time_s,cma_ticks,cma_stall_ticks,"
         "cma_best_remaining\n";
  for (std::size_t i = 0; i < out.size(); ++i) {
    const v::MovingAiOutcome& x = out[i];
    const g2::MovingAiScenario& sc = scen[i];
    csv << x.line << "," << sc.start.x << "," << sc.start.y << "," << sc.goal.x << "," << sc.goal.y
        << "," << fmt("%.8f", x.optimal) << "," << fmt("%.3g", x.tolerance) << ","
        << fmt("%.8f", x.astar.length) << "," << (x.astar_matches ? 1 : 0) << ","
        << fmt("%.8f", x.theta.length) << ",";
    if (x.with_cma)
      csv << v::to_string(x.cma.end) << "," << (x.cma.reached ? 1 : 0) << ","
          << (x.cma.reached ? fmt("%.6f", x.cma.length) : "") << "," << fmt("%.4f", x.cma.time)
          << "," << x.cma.ticks << "," << x.cma.stall_ticks << ","
          << fmt("%.4f", x.cma.best_remaining);
    else
      csv << ",,,,,,";
    csv << "\n";
  }
  md << "# cmasim verify --map " << a.map << "\n\n"
     << "- A* matches the published optimal length: " << s.astar_matches << "/" << s.scenarios
     << " (largest error " << fmt("%.3g", s.astar_max_error)
     << "). Tolerance: half a unit of the last digit the file prints, plus "
     << fmt("%g", g2::kPublishedRelativeTolerance) << " of the length (largest tolerance used "
     << fmt("%.3g", s.max_tolerance) << ")\n"
     << "- Theta*: " << s.theta_reached << "/" << s.scenarios << " solved, length / optimal mean "
     << fmt("%.4f", s.theta_ratio.mean) << " (min " << fmt("%.4f", s.theta_ratio.min) << ", max "
     << fmt("%.4f", s.theta_ratio.max) << ")\n";
  if (run.with_cma) {
    md << "- " << v::to_string(run.cma_method)
       << " (kinematic, 1 cell = " << fmt("%g", run.grid.cell_m)
       << " m, blocked cells as unit boxes, point vehicle): " << s.cma_reached << "/" << s.cma_runs
       << " arrived (" << fmt("%.1f", s.cma_runs ? 100.0 * s.cma_reached / s.cma_runs : 0.0)
       << "%), length / optimal mean " << fmt("%.4f", s.cma_ratio.mean) << " (min "
       << fmt("%.4f", s.cma_ratio.min) << ", max " << fmt("%.4f", s.cma_ratio.max) << ")\n"
       << "- " << v::to_string(run.cma_method) << " runs by how they ended:";
    for (int k = 0; k < v::kGridEndCount; ++k)
      md << (k ? ", " : " ") << v::to_string(static_cast<v::GridEnd>(k)) << " "
         << s.cma_ends[static_cast<std::size_t>(k)];
    md << " (" << s.cma_ticks << " planner ticks in all)\n";
  }
  OutputDir::open(a.out);  // the folder's last component never a link (docs/security.md)
  if (!write_text(a.out + "/movingai.csv", csv.str(), error) ||
      !write_text(a.out + "/movingai.md", md.str(), error)) {
    std::cerr << "cmasim verify: " << error << "\n";
    return kExitFailure;
  }
  std::cerr << "verify: " << scen.size() << " scenarios in " << fmt("%.2f", seconds) << " s\n";
  std::cout << md.str() << "wrote " << a.out << "/movingai.csv, movingai.md\n";
  return s.astar_matches == s.scenarios ? kExitOk : kExitFailure;
}

// The files the chosen mode writes: any of them already in --out needs --force, checked before
// any work (the other modes' files are not this one's to overwrite).
std::vector<std::string> outputs_of(const VerifyArgs& a) {
  std::vector<std::string> files;
  if (a.perception.figure11)
    files.insert(files.end(), {"figure11.md", "figure11.csv", "figure11.png"});
  if (a.perception.figure12)
    files.insert(files.end(), {"figure12.md", "figure12.csv", "figure12.png"});
  if (!files.empty()) return files;
  if (!a.map.empty()) return {"movingai.csv", "movingai.md"};
  if (a.figure4) return {"figure4.md", "figure4.png"};
  return {"verify.csv", "verify.md", "verify.png", "example.png"};
}

bool holds_verify_results(const VerifyArgs& a) {
  std::error_code ec;
  for (const std::string& f : outputs_of(a))
    if (std::filesystem::exists(
            std::filesystem::symlink_status(std::filesystem::path(a.out) / f, ec)))
      return true;
  return false;
}

}  // namespace

void register_verify_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "verify",
      "The paper's numerical verification: CMA vs A*, Theta* and the exact optimum on seeded "
      "random static 2D fields (see docs/verify.md)");
  cmd->add_option("--out", args->out, "output directory")->capture_default_str();
  cmd->add_option("--preset", args->preset,
                  "paper (1..4 obstacles of 5 cm) or hard (20 of 10..60 cm)")
      ->capture_default_str();
  cmd->add_option("--obstacles", args->obstacles, "obstacle count N or range A..B (max 200)");
  cmd->add_option("--size", args->size, "obstacle side S or range A..B [cm]");
  // Every number is range-checked as it is parsed (arg_checks.hpp): NaN or -1 is an error, never
  // the "not given" default the -1 fields stand for.
  cmd->add_option("--placements", args->placements, "random placements per count (paper: 5)")
      ->check(integer_in(1, 1000));
  cmd->add_option("--trials", args->trials, "trials per placement (paper: 3)")
      ->check(integer_in(1, 1000));
  cmd->add_option("--pairs", args->pairs, "crossing (default) or random start/goal pairs");
  cmd->add_option("--clearance", args->clearance,
                  "vehicle radius every planner avoids by [cm] (default 2.5)")
      ->check(number_in(0.0, 1e6, false, "cm"));
  cmd->add_option("--cell", args->cell, "A*/Theta* grid cell [cm] (default 1)")
      ->check(number_in(0.0, 1e6, true, "cm"));
  cmd->add_option("--arc-segments", args->arc_segments, "edges per grown quarter arc (default 8)")
      ->check(integer_in(1, 64));
  cmd->add_option("--jitter", args->jitter,
                  "crossing: start/goal height jitter of trials > 0 [cm] (default 5)")
      ->check(number_in(0.0, 1e6, false, "cm"));
  cmd->add_option("--cma-rate", args->cma_rate,
                  "CMA planner rate [Hz]; sets the step per tick (default: the planner's 48)")
      ->check(number_in(0.0, 10000.0, true, "Hz"));
  add_seed_option(cmd, args->seed_text, "seed of every random draw (default 1)");
  cmd->add_flag("--figure4", args->figure4, "Fig. 4: one obstacle, optimizations on vs off");
  add_perception_figure_flags(cmd, args->perception);
  cmd->add_flag("--check", args->check, "exit 1 if an acceptance check fails");
  cmd->add_flag("--force", args->force, "Overwrite results already in the output directory");
  cmd->add_option("--map", args->map, "Moving AI .map file (with --scen)");
  cmd->add_option("--scen", args->scen, "Moving AI .scen file (with --map)");
  cmd->add_flag("--no-cma", args->no_cma, "Moving AI: skip CMA");
  cmd->add_option("--map-cell", args->map_cell,
                  "Moving AI: metres per map cell as CMA flies it (default 1)")
      ->check(number_in(0.0, 1000.0, true, "m"));
  cmd->add_option("--cma", args->cma_variant, "Moving AI: cma or cma-paper")->capture_default_str();
  cmd->add_option("--jobs,-j", args->jobs,
                  "Moving AI: scenarios run at once (default: every core; the same results)")
      ->check(integer_in(1, 1024));
  cmd->callback([args, &exit_code] {
    v::ProtocolOptions o;
    std::string error;
    args->seed = *parse_seed(args->seed_text, error);  // checked by --seed's validator
    if (!apply_preset(*args, o, error)) {
      std::cerr << "cmasim verify: " << error << "\n";
      exit_code = kExitBadInput;
      return;
    }
    if (args->map.empty() != args->scen.empty()) {
      std::cerr << "cmasim verify: --map and --scen go together\n";
      exit_code = kExitBadInput;
      return;
    }
    if (args->cma_variant != "cma" && args->cma_variant != "cma-paper") {
      std::cerr << "cmasim verify: --cma must be cma or cma-paper\n";
      exit_code = kExitBadInput;
      return;
    }
    if (!args->force && holds_verify_results(*args)) {
      std::cerr << "cmasim: error: " << already_holds_results(args->out) << '\n';
      exit_code = kExitBadInput;
      return;
    }
    try {
      if (run_perception_figures(args->perception, args->out, o, args->check, exit_code)) {
        // done: the perception figures run alone
      } else if (!args->map.empty()) {
        exit_code = run_movingai_files(*args, o);
      } else if (args->figure4) {
        exit_code = run_figure4(*args, o);
      } else {
        exit_code = run_study(*args, o);
      }
    } catch (const OutputDirError& e) {
      std::cerr << "cmasim verify: " << e.what() << "\n";
      exit_code = kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "cmasim verify: " << e.what() << "\n";
      exit_code = kExitFailure;
    }
  });
}

}  // namespace cmasim::cli
