#pragma once
// TumExporter: TUM RGB-D trajectory files, the format evo reads (`evo_traj tum ...`):
//   DIR/tum/drone_<community>_<id>.txt   one per drone (community name made file-safe)
//   DIR/tum/obstacle_<id>.txt            one per obstacle
// The two prefixes keep drones and obstacles apart whatever the communities are called.
// Each line is `timestamp tx ty tz qx qy qz qw`: simulated time [s], the body's position in W
// [m] and its orientation in W as a unit quaternion, scalar LAST (trajectory.csv has it first).
// A RecordSink: lines are formatted on the writer thread into small per-body buffers, appended
// to `<name>.txt.partial` files as they fill, and the files are renamed when the run ends (all
// of them, once every one is written whole).
#include <string>
#include <vector>

#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/recording/record_sink.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::exports {

class TumExporter final : public RecordSink {
 public:
  // Creates tum/ in `out` (never through a link) and an empty .partial file per body (stale
  // .txt files of an earlier run removed). Throws std::runtime_error.
  TumExporter(const WorldSpec& spec, const OutputDir& out);
  void write(const RecordedFrame& frame) override;
  void finish() override;

  // The file name (without directory) of drone i / obstacle i.
  static std::string drone_file(const WorldSpec& spec, int i);
  static std::string obstacle_file(int i);

 private:
  struct Body {
    std::string name;  // final name in tum/
    std::string buffer;
  };
  void flush(Body& b);
  OutputDir dir_;             // tum/
  std::vector<Body> bodies_;  // drones, then obstacles
  bool finished_ = false;
};

}  // namespace cmasim::exports
