#include "verify_perception.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>

#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/perception/figure11.hpp"
#include "cmasim/perception/figure12.hpp"
#include "cmasim/perception/paper_setup.hpp"
#include "cmasim/planner/verify/protocol.hpp"
#include "cmasim/render/canvas.hpp"
#include "cmasim/render/chart.hpp"
#include "cmasim/render/png_io.hpp"
#include "commands.hpp"
#include "verify_plot.hpp"

namespace cmasim::cli {
namespace {

std::string fmt(double v, int decimals = 2) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

render::Rgba heat(double ratio) {
  // 1.0 white-yellow .. 1.5 orange .. 2.5 dark red.
  const double t = std::clamp((ratio - 1.0) / 1.5, 0.0, 1.0);
  const double r = 255, g = 250 - 210 * t, b = 200 - 200 * std::min(1.0, 2 * t);
  return {static_cast<std::uint8_t>(r - 90 * std::max(0.0, t - 0.6) / 0.4),
          static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(std::max(b, 0.0)), 255};
}

// The key to heat(): the ratio from 1 (exact) up, with ticks, as the paper's surface plot has.
void draw_colour_bar(render::Canvas& canvas, const render::PixelBox& box) {
  constexpr double kLo = 1.0, kHi = 2.5;  // heat()'s range; beyond it the colour stays
  const double bar_w = 22, top = box.y + 48, h = box.height - 58;
  canvas.text(box.x, box.y, "observed /", {12.0, render::kInk, true});
  canvas.text(box.x, box.y + 15, "true area", {12.0, render::kInk, true});
  for (int k = 0; k < static_cast<int>(h); ++k) {
    const double ratio = kHi - (kHi - kLo) * (k + 0.5) / h;  // top: the largest
    canvas.fill_rect(box.x, top + k, bar_w, 1.0, heat(ratio));
  }
  const render::Rgba ink = render::kInk;
  canvas.fill_rect(box.x, top, bar_w, 1, ink);
  canvas.fill_rect(box.x, top + h - 1, bar_w, 1, ink);
  canvas.fill_rect(box.x, top, 1, h, ink);
  canvas.fill_rect(box.x + bar_w - 1, top, 1, h, ink);
  for (double r = kLo; r <= kHi + 1e-9; r += 0.25) {
    const double y = top + (kHi - r) / (kHi - kLo) * (h - 1);
    canvas.fill_rect(box.x + bar_w, y, 5, 1, ink);
    canvas.text(box.x + bar_w + 8, y, fmt(r) + (r >= kHi - 1e-9 ? "+" : ""),
                {11.0, ink, false, render::HAlign::Left, render::VAlign::Middle});
  }
  canvas.text(box.x, top + h + 8, "(the paper:", {11.0, ink, false});
  canvas.text(box.x, top + h + 22, "up to 2.33)", {11.0, ink, false});
}

void draw_surface(render::Canvas& canvas, const render::PixelBox& box, const std::string& title,
                  const std::vector<perception::Figure12Cell>& cells, double cell_m) {
  render::ChartSpec spec;
  spec.title = title;
  spec.x_label = "x [cm]";
  spec.y_label = "y [cm]";
  spec.x_lo = 0;
  spec.x_hi = 240;
  spec.y_lo = 0;
  spec.y_hi = 180;
  spec.equal_aspect = true;
  render::Chart chart(canvas, box, spec);
  const double h = 50.0 * cell_m;  // half a cell [cm]
  render::TextStyle label;
  label.size_px = 10.0;
  label.h = render::HAlign::Center;
  label.v = render::VAlign::Middle;
  for (const perception::Figure12Cell& c : cells) {
    const double x = c.x * 100, y = c.y * 100;
    const std::vector<Eigen::Vector2d> quad = {
        {x - h, y - h}, {x + h, y - h}, {x + h, y + h}, {x - h, y + h}};
    chart.polygon(quad, c.in_view ? heat(c.ratio) : render::Rgba{205, 205, 205, 255});
    if (!c.in_view) {
      render::LineStyle s;
      s.color = {140, 140, 140, 255};
      s.thickness_px = 1;
      chart.polyline({{x - h, y - h}, {x + h, y + h}}, s);
      chart.polyline({{x - h, y + h}, {x + h, y - h}}, s);
    }
    const Eigen::Vector2d p = chart.to_px({x, y});
    canvas.text(p.x(), p.y(), c.in_view ? fmt(c.ratio) : "out", label);
  }
  chart.frame();
}

int run_figure12(const std::string& out, bool check) {
  perception::Figure12Options o;
  const auto ideal = perception::figure12(o);
  perception::Figure12Options op = o;
  op.paper_like = true;
  const auto paper_like = perception::figure12(op);
  double peak = 0, peak_paper = 0, worst = 0, worst_issue = 0;
  int in_view = 0;
  std::ostringstream csv, md;
  csv << "x,y,X,Y,in_view,ratio,analytic,issue_form,paper_like\n";
  for (std::size_t i = 0; i < ideal.size(); ++i) {
    const auto& c = ideal[i];
    csv << fmt(c.x, 3) << ',' << fmt(c.y, 3) << ',' << fmt(c.X, 4) << ',' << fmt(c.Y, 4) << ','
        << (c.in_view ? 1 : 0) << ',' << fmt(c.ratio, 4) << ',' << fmt(c.analytic, 4) << ','
        << fmt(c.issue_form, 4) << ',' << fmt(paper_like[i].ratio, 4) << '\n';
    if (!c.in_view) continue;
    ++in_view;
    peak = std::max(peak, c.ratio);
    peak_paper = std::max(peak_paper, paper_like[i].ratio);
    worst = std::max(worst, std::abs(c.ratio / c.analytic - 1));
    worst_issue = std::max(worst_issue, std::abs(c.ratio / c.issue_form - 1));
  }
  const bool ok = worst <= 0.03 && peak <= 1.53 && peak_paper >= 1.8 && peak_paper <= 2.5;
  md << "# cmasim verify --figure12\n\n"
     << "A 5 x 5 x 16 cm obstacle at the centre of each " << o.cell * 100 << " cm cell of the "
     << "240 x 180 cm field, Kinect V1 2.10 m above it, obstacle slice [1.925, 1.97] m, "
     << o.subpixel * o.subpixel
     << " sub-pixel placements per cell. Ratio = observed / true area.\n\n"
     << "- cells fully in view: " << in_view << " of " << ideal.size() << "\n"
     << "- ideal sensor: peak " << fmt(peak) << " (paper: 2.33); worst deviation from the exact "
     << "surface " << fmt(100 * worst) << "% (limit 3%), from the issue's form "
     << fmt(100 * worst_issue) << "%\n"
     << "- paper-like (1 px edge fattening, area converted at the floor's 2.10 m): peak "
     << fmt(peak_paper) << " (expected 1.8-2.5, paper 2.33)\n"
     << "- checks: " << (ok ? "all met" : "NOT met") << "\n";
  const OutputDir dir = OutputDir::open(out);
  render::Canvas canvas(1520, 640);
  draw_surface(canvas, {0, 0, 700, 600}, "Fig. 12, ideal Kinect: observed / true area", ideal,
               o.cell);
  draw_surface(canvas, {700, 0, 700, 600}, "paper-like: 1 px fattening, floor-depth area",
               paper_like, o.cell);
  draw_colour_bar(canvas, {1410, 30, 100, 500});
  canvas.text(20, 612,
              "grey, crossed: not fully in view (the Kinect sees 2.33 x 1.75 m of the floor from "
              "2.10 m)",
              render::TextStyle{});
  dir.write_atomically("figure12.csv", csv.str());
  dir.write_atomically("figure12.md", md.str());
  const render::RgbaImage& img = canvas.image();
  render::write_png(dir, "figure12.png", img.width, img.height, img.rgba.data(), 6);
  std::cout << md.str() << "wrote " << out << "/figure12.md, figure12.csv, figure12.png\n";
  return check && !ok ? kExitFailure : kExitOk;
}

int run_figure11(const std::string& out, const planner::verify::ProtocolOptions& protocol,
                 bool check) {
  std::ostringstream md, csv;
  md << "# cmasim verify --figure11\n\nThe "
     << "verify protocol's instances, CMA (`cma`) planning on "
     << "what an overhead Kinect V1 at 2.10 m sees (vehicle and obstacles by slicing), against the "
     << "ground-truth run. Deviation = (perceived - truth) / truth path length.\n\n";
  csv << "sensor,obstacles,placement,trial,truth_length,perceived_length,deviation_pct,"
         "truth_reached,perceived_reached,perceived_contacts,goal_error_cm,max_vehicle_error_cm\n";
  bool ok = true;
  // figure11.png: the paper's two charts, path length and deviation per obstacle count.
  CountChart lengths{"path length (mean, min..max)", "path length [cm]", {}};
  CountChart deviations{
      "deviation from ground truth (mean, min..max)", "deviation from ground truth [%]", {}};
  std::vector<render::LegendEntry> legend;
  // Mean, min and max per obstacle count of value(run) over the runs where use(run).
  const auto series = [](const std::vector<perception::Figure11Run>& runs, std::string name,
                         render::LineStyle style, auto use, auto value) {
    std::map<int, std::vector<double>> by;
    for (const auto& r : runs)
      if (use(r)) by[r.obstacles].push_back(value(r));
    CountSeries cs{std::move(name), style, {}, {}, {}, {}};
    for (const auto& [n, v] : by) {
      double sum = 0;
      for (double x : v) sum += x;
      cs.x.push_back(n);
      cs.mean.push_back(sum / static_cast<double>(v.size()));
      cs.lo.push_back(*std::min_element(v.begin(), v.end()));
      cs.hi.push_back(*std::max_element(v.begin(), v.end()));
    }
    return cs;
  };
  for (const SensorNoise noise : {SensorNoise::Ideal, SensorNoise::Realistic}) {
    perception::Figure11Options o;
    o.protocol = protocol;
    o.noise = noise;
    o.shadows = noise == SensorNoise::Realistic;
    const char* name = noise == SensorNoise::Ideal ? "ideal" : "realistic";
    std::cerr << "figure11: " << name << " sensor...\n";
    const auto runs = perception::figure11(o);
    {
      using R = perception::Figure11Run;
      render::LineStyle style = method_style(planner::verify::Method::CmaPaper);  // blue
      if (noise == SensorNoise::Realistic) style = method_style(planner::verify::Method::CmaRaw);
      if (noise == SensorNoise::Ideal) {
        const render::LineStyle truth = method_style(planner::verify::Method::Cma);
        lengths.series.push_back(series(
            runs, "ground truth", truth, [](const R& r) { return r.truth_reached; },
            [](const R& r) { return r.truth_length; }));
        legend.push_back({"ground truth", truth});
      }
      const std::string label = std::string(name) + " Kinect";
      lengths.series.push_back(series(
          runs, label, style, [](const R& r) { return r.perceived_reached; },
          [](const R& r) { return r.perceived_length; }));
      deviations.series.push_back(series(
          runs, label, style, [](const R& r) { return r.truth_reached && r.perceived_reached; },
          [](const R& r) { return r.deviation; }));
      legend.push_back({label, style});
    }
    struct Agg {
      int runs = 0, reached = 0, contacts = 0;
      double mean = 0, lo = 1e9, hi = -1e9;
      int n = 0;
    };
    std::map<int, Agg> by;
    for (const auto& r : runs) {
      csv << name << ',' << r.obstacles << ',' << r.placement << ',' << r.trial << ','
          << fmt(r.truth_length, 3) << ',' << fmt(r.perceived_length, 3) << ','
          << fmt(r.deviation, 3) << ',' << r.truth_reached << ',' << r.perceived_reached << ','
          << r.perceived_contacts << ',' << fmt(r.goal_error_cm, 3) << ','
          << fmt(r.max_vehicle_error_cm, 3) << '\n';
      Agg& a = by[r.obstacles];
      ++a.runs;
      a.reached += r.perceived_reached;
      a.contacts += r.perceived_contacts > 0;
      if (r.truth_reached && r.perceived_reached) {
        a.mean += r.deviation;
        a.lo = std::min(a.lo, r.deviation);
        a.hi = std::max(a.hi, r.deviation);
        ++a.n;
      }
    }
    md << "## " << name
       << " sensor\n\n| obstacles | runs | reached | runs with contact | mean dev [%] | min | max "
          "|\n"
       << "|---|---|---|---|---|---|---|\n";
    int total = 0, reached = 0, contacts = 0;
    double lo = 1e9, hi = -1e9;
    for (auto& [n, a] : by) {
      md << "| " << n << " | " << a.runs << " | " << a.reached << " | " << a.contacts << " | "
         << fmt(a.n ? a.mean / a.n : 0) << " | " << fmt(a.lo) << " | " << fmt(a.hi) << " |\n";
      total += a.runs;
      reached += a.reached;
      contacts += a.contacts;
      lo = std::min(lo, a.lo);
      hi = std::max(hi, a.hi);
    }
    const bool met = noise == SensorNoise::Ideal
                         ? (contacts == 0 && lo >= -1.0 && hi <= 1.0 && reached == total)
                         : (contacts == 0 && reached >= 0.95 * total);
    ok = ok && met;
    md << "\n- " << name << ": " << reached << "/" << total << " reached, " << contacts
       << " runs with contact, deviations " << fmt(lo) << " .. " << fmt(hi)
       << "% (paper: -0.5 .. +5.2%); "
       << (noise == SensorNoise::Ideal ? "target: within +-1%, 0 contacts: "
                                       : "target: 0 contacts, >= 95% success: ")
       << (met ? "met" : "NOT met") << "\n\n";
  }
  const OutputDir dir = OutputDir::open(out);
  dir.write_atomically("figure11.csv", csv.str());
  dir.write_atomically("figure11.md", md.str());
  const render::RgbaImage img =
      counts_figure("Fig. 11: CMA planning on what a simulated overhead Kinect V1 sees", lengths,
                    deviations, legend, "cma planning on");
  render::write_png(dir, "figure11.png", img.width, img.height, img.rgba.data(), 6);
  std::cout << md.str() << "wrote " << out << "/figure11.md, figure11.csv, figure11.png\n";
  return check && !ok ? kExitFailure : kExitOk;
}

}  // namespace

void add_perception_figure_flags(CLI::App* cmd, PerceptionFigureArgs& args) {
  cmd->add_flag("--figure11", args.figure11,
                "Fig. 11: CMA on what a simulated Kinect sees, against ground truth");
  cmd->add_flag("--figure12", args.figure12,
                "Fig. 12: observed area of a 25 cm^2 obstacle across the field");
}

bool run_perception_figures(const PerceptionFigureArgs& args, const std::string& out,
                            const planner::verify::ProtocolOptions& protocol, bool check,
                            int& exit_code) {
  if (!args.figure11 && !args.figure12) return false;
  exit_code = kExitOk;
  if (args.figure12) exit_code = std::max(exit_code, run_figure12(out, check));
  if (args.figure11) exit_code = std::max(exit_code, run_figure11(out, protocol, check));
  return true;
}

}  // namespace cmasim::cli
