// cmasim._run: what `cmasim run` does (cli/job/run_job.hpp), with Python planners for external
// communities and Ctrl-C as KeyboardInterrupt.
#include <pybind11/stl.h>

#include <atomic>

#include "bindings.hpp"
#include "cmasim/engine/simulation.hpp"
#include "external_planner.hpp"
#include "run_job.hpp"

namespace cmasim::python {
namespace {

// Ticks between two checks for Ctrl-C during a run.
constexpr std::int64_t kSignalCheckTicks = 256;

// Polls Python's signal handlers (with the GIL) every kSignalCheckTicks; on an exception
// (KeyboardInterrupt) it raises the run's stop flag and keeps the exception for later, so the
// run ends as `cmasim run` does on SIGINT: complete rows, summary.json with complete: false.
class SignalCheck final : public SimInspector {
 public:
  void on_step(const Simulation& sim) override {
    if (sim.state().tick % kSignalCheckTicks != 0 || stop.load()) return;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      error.emplace();
      stop.store(true);
    }
  }
  std::atomic<bool> stop{false};
  std::optional<py::error_already_set> error;
};

}  // namespace

void bind_run(py::module_& m) {
  m.def(
      "_run",
      [](const World& world, const std::string& out, bool force, bool frames, bool video,
         std::vector<std::string> cameras, bool mcap, std::optional<std::string> compression,
         bool tum, bool time_stamp, bool progress, py::object planner, bool space_check) {
        const WorldSpec& spec = *world.spec;
        if (holds_run_results(out) && !force)
          throw py::value_error("'" + out +
                                "' already holds results; pass force=True to overwrite them");
        if (frames && video) throw py::value_error("frames and video exclude each other");
        RunJobOptions job;
        job.out = out;
        job.force = force;
        job.frames = frames;
        job.video = video;
        job.cameras = std::move(cameras);
        job.mcap = mcap;
        if (compression) {
          if (*compression == "none")
            job.mcap_compression = McapCompressionKind::None;
          else if (*compression == "zstd")
            job.mcap_compression = McapCompressionKind::Zstd;
          else if (*compression == "lz4")
            job.mcap_compression = McapCompressionKind::Lz4;
          else
            throw py::value_error("mcap_compression must be 'none', 'zstd' or 'lz4'");
        }
        job.tum = tum;
        job.time_stamp = time_stamp;
        job.progress = progress;
        job.space_check = space_check;

        PyPlanner py_planner(world.spec);
        bool external = false;
        for (const CommunitySpec& c : spec.communities) external = external || c.external_planner;
        if (py::isinstance<py::dict>(planner)) {
          for (const auto& [k, v] : planner.cast<py::dict>())
            py_planner.set_callback(community_index(spec, py::reinterpret_borrow<py::object>(k)),
                                    py::reinterpret_borrow<py::object>(v));
        } else if (!planner.is_none()) {
          if (!external)
            throw py::value_error(
                "planner= was given, but the world has no community with planner: {type: "
                "external}");
          for (int c = 0; c < static_cast<int>(spec.communities.size()); ++c)
            if (spec.communities[c].external_planner) py_planner.set_callback(c, planner);
        }
        for (int c = 0; c < static_cast<int>(spec.communities.size()); ++c) {
          const CommunitySpec& cs = spec.communities[c];
          if (cs.external_planner && cs.count > 0 && !py_planner.has_callback(c))
            throw py::value_error("community '" + cs.name +
                                  "' has an external planner: pass planner=callable (or a dict "
                                  "{community: callable}) to give it setpoints");
        }
        if (external) job.external_planner = &py_planner;

        SignalCheck signals;
        job.stop = &signals.stop;
        job.inspectors.push_back(&signals);
        RunJobResult r;
        {
          py::gil_scoped_release release;
          try {
            r = run_job(spec, job);
          } catch (const RunSetupError& e) {
            throw py::value_error(e.what());
          }
        }
        if (signals.error) throw *signals.error;
        if (!r.render_error.empty())
          throw std::runtime_error("rendering failed: " + r.render_error);
        py::dict d;
        d["outcome"] = to_string(r.run.outcome);
        d["failure"] = r.run.failure;
        return d;
      },
      py::arg("world"), py::arg("out"), py::arg("force"), py::arg("frames"), py::arg("video"),
      py::arg("cameras"), py::arg("mcap"), py::arg("mcap_compression"), py::arg("tum"),
      py::arg("time_stamp"), py::arg("progress"), py::arg("planner"), py::arg("space_check") = true,
      "Internal: cmasim.run() without the summary.json reading.");
}

}  // namespace cmasim::python
