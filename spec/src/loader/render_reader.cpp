#include "loader/render_reader.hpp"

#include <map>

#include "loader/name_reader.hpp"

namespace cmasim::loader {
namespace {

constexpr std::string_view kRecordKeys[] = {"rate", "mcap", "mcap_compression", "tum"};
constexpr std::string_view kRenderKeys[] = {"width", "height", "fps", "cameras"};
constexpr std::string_view kCameraKeys[] = {"name", "position", "look_at", "fov"};
constexpr std::string_view kBuiltinCameras[] = {"overview", "top", "follow"};
constexpr int kMaxImageSide = 8192;
constexpr std::size_t kMaxCameras = 64;

}  // namespace

void read_record(Reader& r, const YAML::Node& n, RecordSpec& out) {
  out.loc = r.loc(n);
  if (!r.expect_map(n, "'record'")) return;
  r.check_keys(n, kRecordKeys, "'record'");
  r.opt_number(n, "rate", out.rate_hz, positive("Hz"));
  r.opt_bool(n, "mcap", out.mcap);
  r.opt_bool(n, "tum", out.tum);
  if (const YAML::Node c = n["mcap_compression"]; c.IsDefined()) {
    if (const auto s = r.string(c, "mcap_compression")) {
      if (*s == "none") {
        out.mcap_compression = McapCompressionKind::None;
      } else if (*s == "zstd") {
        out.mcap_compression = McapCompressionKind::Zstd;
      } else if (*s == "lz4") {
        out.mcap_compression = McapCompressionKind::Lz4;
      } else {
        r.error(c, "unknown mcap_compression '" + *s + "'; expected none, zstd or lz4");
      }
    }
  }
}

void read_render(Reader& r, const YAML::Node& n, RenderSpec& out) {
  out.loc = r.loc(n);
  if (!r.expect_map(n, "'render'")) return;
  r.check_keys(n, kRenderKeys, "'render'");
  r.opt_int(n, "width", out.width, 16, kMaxImageSide);
  r.opt_int(n, "height", out.height, 16, kMaxImageSide);
  r.opt_number(n, "fps", out.fps, {0.0, 1000.0, true, false, "Hz"});
  const YAML::Node cams = n["cameras"];
  if (!cams.IsDefined()) return;
  if (!cams.IsSequence()) {
    r.error(cams, "expected a sequence of cameras for 'cameras', got " + describe_node(cams));
    return;
  }
  if (cams.size() > kMaxCameras) {
    r.error(cams, "too many cameras: " + std::to_string(cams.size()) + ", at most " +
                      std::to_string(kMaxCameras));
    return;
  }
  std::map<std::string, int> names;
  for (std::size_t i = 0; i < cams.size(); ++i) {
    const YAML::Node c = cams[i];
    if (!r.expect_map(c, "a camera")) continue;
    r.check_keys(c, kCameraKeys, "a camera");
    CameraSpec cam;
    cam.loc = r.loc(c);
    for (const char* key : {"name", "position", "look_at"}) r.require(c, key, "a camera");
    if (c["name"].IsDefined()) {
      if (auto s = read_name(r, c["name"], "a camera's")) {
        cam.name = *s;
        bool builtin = false;
        for (auto b : kBuiltinCameras) builtin = builtin || b == *s;
        if (builtin)
          r.error(c["name"], "camera name '" + *s + "' is taken by a built-in camera (" +
                                 join(kBuiltinCameras) + ")");
        else if (!names.emplace(*s, 0).second)
          r.error(c["name"], "duplicate camera name '" + *s + "'");
      }
    }
    r.opt_vec3(c, "position", cam.position_W);
    r.opt_vec3(c, "look_at", cam.look_at_W);
    r.opt_number(c, "fov", cam.fov_deg, {0.0, 180.0, true, true, "deg"});
    if (c["position"].IsDefined() && c["look_at"].IsDefined() &&
        (cam.position_W - cam.look_at_W).norm() < 1e-9)
      r.error(c, "a camera's look_at must differ from its position");
    out.cameras.push_back(cam);
  }
}

}  // namespace cmasim::loader
