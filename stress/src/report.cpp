#include "cmasim/stress/report.hpp"

#include <algorithm>
#include <cstdio>
#include <set>
#include <stdexcept>

namespace cmasim::stress {
namespace {

using nlohmann::json;

json limits_json(const InvariantLimits& l) {
  return {{"min_depth", l.min_depth},
          {"depth_fraction", l.depth_fraction},
          {"max_overlap_time", l.max_overlap_time},
          {"energy_tolerance", l.energy_tolerance},
          {"momentum_tolerance", l.momentum_tolerance},
          {"setpoint_slack", l.setpoint_slack}};
}

InvariantLimits limits_from_json(const json& j) {
  InvariantLimits l;
  l.min_depth = j.at("min_depth").get<double>();
  l.depth_fraction = j.at("depth_fraction").get<double>();
  l.max_overlap_time = j.at("max_overlap_time").get<double>();
  l.energy_tolerance = j.at("energy_tolerance").get<double>();
  l.momentum_tolerance = j.at("momentum_tolerance").get<double>();
  l.setpoint_slack = j.at("setpoint_slack").get<double>();
  return l;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

bool in_shard(int index, int shard_index, int shard_count) {
  return index % shard_count == shard_index - 1;
}

std::string fail_file_name(std::uint64_t seed) {
  return "fail_" + std::to_string(seed) + ".yaml";
}

json report_json(const Report& report) {
  const CampaignInfo& c = report.info;
  json j;
  j["campaign"] = {
      {"mode", c.mode},     {"generator", kGeneratorVersion}, {"seed", c.seed},
      {"trials", c.trials}, {"rerun_every", c.rerun_every},   {"limits", limits_json(c.limits)}};
  j["shard"] = {{"index", c.shard_index}, {"count", c.shard_count}};
  j["complete"] = report.complete;

  // Aggregates over the trials.
  int failed = 0, reruns = 0;
  std::int64_t steps = 0, body_steps = 0;
  double sim_time = 0.0;
  int contacts[kContactKinds] = {};
  std::int64_t ticks_by_kind[kInvariantCount] = {};
  int trials_by_kind[kInvariantCount] = {};
  InvariantMargins worst;
  json failing = json::array(), trials = json::array(), wall = json::array();
  const TrialResult* slowest = nullptr;
  for (const TrialResult& r : report.trials) {
    steps += r.steps;
    body_steps += r.steps * (r.obstacles + r.drones);
    sim_time += r.sim_time;
    reruns += r.rerun ? 1 : 0;
    for (int k = 0; k < kContactKinds; ++k) contacts[k] += r.contacts[k];
    json kinds = json::array();
    for (int k = 0; k < kInvariantCount; ++k) {
      ticks_by_kind[k] += r.violations[k];
      if (r.violations[k] > 0) {
        ++trials_by_kind[k];
        kinds.push_back(std::string(to_string(static_cast<Invariant>(k))));
      }
    }
    worst.max_depth = std::max(worst.max_depth, r.margins.max_depth);
    worst.max_outside = std::max(worst.max_outside, r.margins.max_outside);
    worst.max_energy_drift = std::max(worst.max_energy_drift, r.margins.max_energy_drift);
    worst.max_momentum_residual =
        std::max(worst.max_momentum_residual, r.margins.max_momentum_residual);
    worst.max_setpoint_ratio = std::max(worst.max_setpoint_ratio, r.margins.max_setpoint_ratio);
    if (!r.passed()) {
      ++failed;
      failing.push_back({{"index", r.index},
                         {"seed", r.seed},
                         {"outcome", r.outcome},
                         {"violations", kinds},
                         {"world_file", c.mode == "generated" ? fail_file_name(r.seed) : r.world}});
    }
    json t = to_json(r);
    t.erase("wall_time");  // timing lives under "timing"
    trials.push_back(std::move(t));
    wall.push_back({{"index", r.index}, {"wall_time", r.wall_time}});
    if (!slowest || r.wall_time > slowest->wall_time) slowest = &r;
  }
  j["passed"] = failed == 0 && report.complete;
  j["trials_run"] = report.trials.size();
  j["trials_failed"] = failed;
  json by_kind = json::object(), ticks = json::object();
  for (int k = 0; k < kInvariantCount; ++k) {
    const std::string name(to_string(static_cast<Invariant>(k)));
    by_kind[name] = trials_by_kind[k];
    ticks[name] = ticks_by_kind[k];
  }
  j["violations"] = {{"trials", by_kind}, {"ticks", ticks}};
  j["failing"] = failing;
  json cj;
  for (int k = 0; k < kContactKinds; ++k) cj[kContactKeys[k]] = contacts[k];
  j["contacts"] = cj;
  j["totals"] = {
      {"steps", steps}, {"body_steps", body_steps}, {"sim_time", sim_time}, {"reruns", reruns}};
  j["margins"] = {{"max_depth", worst.max_depth},
                  {"max_outside", worst.max_outside},
                  {"max_energy_drift", worst.max_energy_drift},
                  {"max_momentum_residual", worst.max_momentum_residual},
                  {"max_setpoint_ratio", worst.max_setpoint_ratio}};
  j["trials"] = trials;

  const double w = report.wall_time;
  j["timing"] = {{"wall_time", w},
                 {"jobs", report.jobs},
                 {"shards_merged", report.shards_merged},
                 {"trials_per_second", w > 0 ? report.trials.size() / w : 0.0},
                 {"steps_per_second", w > 0 ? steps / w : 0.0},
                 {"body_steps_per_second", w > 0 ? body_steps / w : 0.0},
                 {"slowest_trial", slowest ? json{{"index", slowest->index},
                                                  {"seed", slowest->seed},
                                                  {"wall_time", slowest->wall_time},
                                                  {"obstacles", slowest->obstacles},
                                                  {"drones", slowest->drones}}
                                           : json(nullptr)},
                 {"trials", wall}};
  return j;
}

std::string report_markdown(const Report& report) {
  const json j = report_json(report);
  std::string md = "# cmasim stress report\n\n";
  const CampaignInfo& c = report.info;
  md += "Campaign: " + c.mode + ", seed " + std::to_string(c.seed) + ", " +
        std::to_string(c.trials) + " trials";
  if (c.shard_count > 1)
    md += ", shard " + std::to_string(c.shard_index) + "/" + std::to_string(c.shard_count);
  md += ". Generator " + std::string(kGeneratorVersion) + ".\n\n";
  md += std::string("**") + (j["passed"].get<bool>() ? "PASSED" : "FAILED") +
        "**: " + std::to_string(j["trials_run"].get<int>()) + " trials run, " +
        std::to_string(j["trials_failed"].get<int>()) + " failed" +
        (report.complete ? "" : " (incomplete: interrupted)") + ".\n\n";

  md += "## Invariant violations\n\n| invariant | trials | ticks |\n|---|---:|---:|\n";
  for (int k = 0; k < kInvariantCount; ++k) {
    const std::string name(to_string(static_cast<Invariant>(k)));
    md += "| " + name + " | " + std::to_string(j["violations"]["trials"][name].get<int>()) + " | " +
          std::to_string(j["violations"]["ticks"][name].get<std::int64_t>()) + " |\n";
  }
  md += "\n## Contacts started\n\n| kind | count |\n|---|---:|\n";
  for (const char* k : kContactKeys)
    md += "| " + std::string(k) + " | " + std::to_string(j["contacts"][k].get<int>()) + " |\n";

  const json& m = j["margins"];
  md += "\n## Closest approach to the limits (worst trial)\n\n";
  md += "- deepest overlap: " + fmt("%.4g", m["max_depth"].get<double>()) + " m (limit: max(" +
        fmt("%.3g", c.limits.min_depth) + " m, " + fmt("%.3g", c.limits.depth_fraction) +
        " x smaller half-extent) for " + fmt("%.3g", c.limits.max_overlap_time) + " s)\n";
  md += "- farthest beyond a wall: " + fmt("%.4g", m["max_outside"].get<double>()) +
        " m (allowed for at most " + fmt("%.3g", c.limits.max_overlap_time) + " s)\n";
  md += "- obstacle energy drift: " + fmt("%.3g", m["max_energy_drift"].get<double>()) +
        " (limit " + fmt("%.3g", c.limits.energy_tolerance) + ")\n";
  md += "- momentum residual: " + fmt("%.3g", m["max_momentum_residual"].get<double>()) +
        " (limit " + fmt("%.3g", c.limits.momentum_tolerance) + ")\n";
  md += "- setpoint speed / vmax: " + fmt("%.6f", m["max_setpoint_ratio"].get<double>()) + "\n";

  if (!j["failing"].empty()) {
    md +=
        "\n## Failing trials\n\n| index | seed | outcome | violations | world file |\n"
        "|---:|---:|---|---|---|\n";
    for (const json& f : j["failing"]) {
      std::string kinds;
      for (const json& k : f["violations"])
        kinds += (kinds.empty() ? "" : ", ") + k.get<std::string>();
      md += "| " + std::to_string(f["index"].get<int>()) + " | " +
            std::to_string(f["seed"].get<std::uint64_t>()) + " | " +
            f["outcome"].get<std::string>() + " | " + kinds + " | " +
            f["world_file"].get<std::string>() + " |\n";
    }
    md += "\nFirst violation of each kind:\n\n";
    for (const TrialResult& r : report.trials)
      for (const Violation& v : r.first_violations)
        md += "- trial " + std::to_string(r.index) + ": " + v.message + "\n";
  }

  const json& t = j["timing"];
  md += "\n## Timing\n\n";
  md += "- wall time: " + fmt("%.1f", t["wall_time"].get<double>()) + " s with " +
        std::to_string(t["jobs"].get<int>()) + " jobs";
  if (report.shards_merged > 1)
    md += " (sum over " + std::to_string(report.shards_merged) + " shards)";
  md += "\n- throughput: " + fmt("%.2f", t["trials_per_second"].get<double>()) + " trials/s, " +
        fmt("%.3g", t["body_steps_per_second"].get<double>()) + " body-steps/s\n";
  if (!t["slowest_trial"].is_null())
    md += "- slowest trial: " + std::to_string(t["slowest_trial"]["index"].get<int>()) + " (" +
          fmt("%.2f", t["slowest_trial"]["wall_time"].get<double>()) + " s, " +
          std::to_string(t["slowest_trial"]["obstacles"].get<int>()) + " obstacles, " +
          std::to_string(t["slowest_trial"]["drones"].get<int>()) + " drones)\n";
  return md;
}

Report report_from_json(const json& j) {
  try {
    Report r;
    const json& c = j.at("campaign");
    r.info.mode = c.at("mode").get<std::string>();
    if (c.at("generator").get<std::string>() != kGeneratorVersion)
      throw std::runtime_error("it was made by generator " + c.at("generator").get<std::string>() +
                               ", this cmasim has " + kGeneratorVersion);
    r.info.seed = c.at("seed").get<std::uint64_t>();
    r.info.trials = c.at("trials").get<int>();
    r.info.rerun_every = c.at("rerun_every").get<int>();
    r.info.limits = limits_from_json(c.at("limits"));
    r.info.shard_index = j.at("shard").at("index").get<int>();
    r.info.shard_count = j.at("shard").at("count").get<int>();
    r.complete = j.at("complete").get<bool>();
    const json& timing = j.at("timing");
    r.wall_time = timing.at("wall_time").get<double>();
    r.jobs = timing.at("jobs").get<int>();
    r.shards_merged = timing.at("shards_merged").get<int>();
    std::vector<double> wall;
    for (const json& t : timing.at("trials")) wall.push_back(t.at("wall_time").get<double>());
    const json& trials = j.at("trials");
    if (wall.size() != trials.size())
      throw std::runtime_error("timing.trials does not match trials");
    for (std::size_t i = 0; i < trials.size(); ++i) {
      json t = trials[i];
      t["wall_time"] = wall[i];
      r.trials.push_back(trial_from_json(t));
    }
    return r;
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("malformed report: ") + e.what());
  }
}

Report merge_reports(const std::vector<Report>& shards) {
  if (shards.empty()) throw std::runtime_error("no reports to merge");
  const CampaignInfo& first = shards.front().info;
  if (first.mode != "generated") throw std::runtime_error("only generated campaigns have shards");
  Report merged;
  merged.info = first;
  merged.info.shard_index = 1;
  merged.info.shard_count = 1;
  merged.complete = true;
  merged.wall_time = 0.0;
  merged.jobs = 0;
  merged.shards_merged = 0;
  std::set<int> shard_seen, index_seen;
  for (const Report& s : shards) {
    const CampaignInfo& c = s.info;
    if (c.mode != first.mode || c.seed != first.seed || c.trials != first.trials ||
        c.shard_count != first.shard_count || c.rerun_every != first.rerun_every ||
        limits_json(c.limits) != limits_json(first.limits))
      throw std::runtime_error(
          "the reports are not shards of one campaign (seed, trials, shard "
          "count, rerun-every and limits must agree)");
    if (!shard_seen.insert(c.shard_index).second)
      throw std::runtime_error("shard " + std::to_string(c.shard_index) + "/" +
                               std::to_string(c.shard_count) + " is given twice");
    merged.complete = merged.complete && s.complete;
    merged.wall_time += s.wall_time;
    merged.jobs = std::max(merged.jobs, s.jobs);
    merged.shards_merged += s.shards_merged;
    for (const TrialResult& t : s.trials) {
      if (!in_shard(t.index, c.shard_index, c.shard_count) || !index_seen.insert(t.index).second)
        throw std::runtime_error("trial " + std::to_string(t.index) + " does not belong to shard " +
                                 std::to_string(c.shard_index) + "/" +
                                 std::to_string(c.shard_count) + " or is duplicated");
      merged.trials.push_back(t);
    }
  }
  // A missing shard leaves the merged campaign incomplete, like an interrupted single run.
  if (static_cast<int>(shard_seen.size()) != first.shard_count) merged.complete = false;
  std::sort(merged.trials.begin(), merged.trials.end(),
            [](const TrialResult& a, const TrialResult& b) { return a.index < b.index; });
  return merged;
}

}  // namespace cmasim::stress
