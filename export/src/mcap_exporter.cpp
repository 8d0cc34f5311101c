// McapExporter: the run as Foxglove JSON messages in an MCAP file (see mcap_exporter.hpp).
#include "cmasim/export/mcap_exporter.hpp"

#include <cstdio>
#include <filesystem>
#include <iterator>

#include "cmasim/export/base64.hpp"
#include "cmasim/render/renderer.hpp"
#include "drone_state_schema.hpp"
#include "foxglove_schemas.hpp"
#include "json_out.hpp"

namespace cmasim::exports {
namespace {

constexpr const char* kStatusNames[] = {"moving", "arrived", "braking", "stalled", "escaping"};
const Rgba01 kObstacleColor{0.62, 0.64, 0.68, 1.0};
const Rgba01 kFloorColor{0.85, 0.86, 0.84, 1.0};
const Rgba01 kEdgeColor{0.35, 0.36, 0.40, 1.0};

Rgba01 community_rgba(int c) {
  const Eigen::Vector3f v = render::community_color(c);
  return {v.x(), v.y(), v.z(), 1.0};
}

// The fixed parts of a foxglove.SceneEntity around one kind of primitive.
void begin_entity(JsonOut& j, std::uint64_t ns, std::string_view frame, std::string_view id,
                  bool frame_locked, std::string_view metadata_json) {
  j.raw("{\"timestamp\":").time(ns).raw(",\"frame_id\":").string(frame);
  j.raw(",\"id\":").string(id).raw(",\"lifetime\":{\"sec\":0,\"nsec\":0},\"frame_locked\":");
  j.boolean(frame_locked).raw(",\"metadata\":").raw(metadata_json);
}
// `arrays` lists the primitive arrays in the schema's order; the one named `kind` gets `body`.
void end_entity(JsonOut& j, std::string_view kind, std::string_view body) {
  static constexpr std::string_view kArrays[] = {"arrows", "cubes",     "spheres", "cylinders",
                                                 "lines",  "triangles", "texts",   "models"};
  for (std::string_view a : kArrays) {
    j.raw(",\"").raw(a).raw("\":[");
    if (a == kind) j.raw(body);
    j.raw("]");
  }
  j.raw("}");
}

// A triangle list of a mesh, in its own frame (pose identity), indexed.
std::string triangle_list(const MeshData& mesh, const Rgba01& color) {
  JsonOut j;
  j.raw("{\"pose\":").pose(Vec3::Zero(), Quat::Identity()).raw(",\"points\":[");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (i) j.raw(",");
    j.vec3(mesh.vertices[i]);
  }
  j.raw("],\"color\":").color(color).raw(",\"colors\":[],\"indices\":[");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (t || k) j.raw(",");
      j.integer(mesh.triangles[t][static_cast<std::size_t>(k)]);
    }
  }
  j.raw("]}");
  return std::move(j.str());
}

// "size" and the closing fields of a primitive posed by the caller.
void primitive_tail(JsonOut& j, const ObstacleSpec& o, const Rgba01& color) {
  switch (o.shape) {
    case ShapeKind::Sphere:
      j.raw(",\"size\":").vec3(2 * o.radius, 2 * o.radius, 2 * o.radius);
      break;
    case ShapeKind::Cylinder:
      j.raw(",\"size\":").vec3(2 * o.radius, 2 * o.radius, o.height);
      j.raw(",\"bottom_scale\":1,\"top_scale\":1");
      break;
    case ShapeKind::Box:
    case ShapeKind::Mesh:
      j.raw(",\"size\":").vec3(o.size);
      break;
  }
  j.raw(",\"color\":").color(color).raw("}");
}

const char* primitive_array(ShapeKind k) {
  switch (k) {
    case ShapeKind::Sphere:
      return "spheres";
    case ShapeKind::Cylinder:
      return "cylinders";
    case ShapeKind::Box:
      return "cubes";
    case ShapeKind::Mesh:
      return "triangles";
  }
  return "cubes";
}

std::string pair_metadata(std::initializer_list<std::pair<std::string_view, std::string>> kv) {
  JsonOut j;
  j.raw("[");
  bool first = true;
  for (const auto& [k, v] : kv) {
    if (!first) j.raw(",");
    first = false;
    j.raw("{\"key\":").string(k).raw(",\"value\":").string(v).raw("}");
  }
  j.raw("]");
  return std::move(j.str());
}

}  // namespace

McapExporter::McapExporter(const WorldSpec& spec, const OutputDir& out,
                           const McapExportOptions& options)
    : spec_(spec),
      options_(options),
      path_(out.display("run.mcap")),
      json_(std::make_unique<JsonOut>()),
      image_json_(std::make_unique<JsonOut>()) {
  McapWriterOptions wo;
  wo.compression = options.compression;
  wo.library = "cmasim 0.1.0";
  wo.threaded = options.threaded;
  writer_ = std::make_unique<McapWriter>(out, "run.mcap", wo);

  const auto schema = [&](std::string_view name, std::string_view text) {
    return writer_->add_schema(name, "jsonschema", text);
  };
  const std::uint16_t s_scene = schema("foxglove.SceneUpdate", foxglove_schema::kSceneUpdate);
  const std::uint16_t s_tf = schema("foxglove.FrameTransforms", foxglove_schema::kFrameTransforms);
  const std::uint16_t s_poses = schema("foxglove.PosesInFrame", foxglove_schema::kPosesInFrame);
  const std::uint16_t s_log = schema("foxglove.Log", foxglove_schema::kLog);
  const std::uint16_t s_state = schema("cmasim.DroneState", kDroneStateSchema);
  const std::uint16_t s_image =
      options.cameras.empty() && options.depth_sensors.empty()
          ? 0
          : schema("foxglove.CompressedImage", foxglove_schema::kCompressedImage);

  ch_tf_ = writer_->add_channel(s_tf, "/tf", "json");
  ch_obstacles_ = writer_->add_channel(s_scene, "/scene/obstacles", "json");
  ch_drones_ = writer_->add_channel(s_scene, "/scene/drones", "json");
  ch_poses_ = writer_->add_channel(s_poses, "/drones/poses", "json");
  ch_contacts_ = writer_->add_channel(s_log, "/contacts", "json");
  for (std::size_t i = 0; i < spec.drones.size(); ++i) {
    const std::string& community = spec.communities[spec.drones[i].community].name;
    ch_state_.push_back(writer_->add_channel(s_state, "/drone_" + std::to_string(i) + "/state",
                                             "json", {{"community", community}}));
    body_name_.push_back("drone " + std::to_string(i) + " (" + community + ")");
  }
  for (const std::string& cam : options.cameras)
    ch_camera_.push_back(writer_->add_channel(s_image, "/camera/" + cam, "json"));
  for (const std::string& sensor : options.depth_sensors)
    ch_depth_.push_back(writer_->add_channel(s_image, "/depth/" + sensor, "json"));

  // Shapes formatted once: a drone's model mesh (or its collision cylinder), an obstacle's
  // triangle list.
  for (const DroneSpec& d : spec.drones) {
    const VehicleModel& m = spec.models[static_cast<std::size_t>(d.model)];
    const Rgba01 c = community_rgba(d.community);
    if (m.mesh >= 0 && m.mesh < static_cast<int>(spec.meshes.size())) {
      drone_mesh_json_.push_back(triangle_list(spec.meshes[static_cast<std::size_t>(m.mesh)], c));
    } else {
      ObstacleSpec disc;
      disc.shape = ShapeKind::Cylinder;
      disc.radius = m.collision_radius > 0 ? m.collision_radius : 0.1;
      disc.height = m.collision_height > 0 ? m.collision_height : 0.3 * disc.radius;
      JsonOut j;
      j.raw("{\"pose\":").pose(Vec3::Zero(), Quat::Identity());
      primitive_tail(j, disc, c);
      drone_mesh_json_.push_back(std::move(j.str()));
    }
  }
  // Entities as text with the timestamp (and a primitive's pose) left out: an entity is then
  // `{"timestamp":` TIME head [POSE tail].
  constexpr std::string_view kZeroTime = "{\"timestamp\":{\"sec\":0,\"nsec\":0}";
  const auto after_time = [&](const std::string& text) { return text.substr(kZeroTime.size()); };
  {
    JsonOut j;
    const Vec3& a = spec.arena.size;
    begin_entity(j, 0, "world", "arena", false, "[]");
    j.raw(",\"arrows\":[],\"cubes\":[{\"pose\":")
        .pose(Vec3(0.5 * a.x(), 0.5 * a.y(), -0.01), Quat::Identity());
    j.raw(",\"size\":").vec3(a.x(), a.y(), 0.02).raw(",\"color\":").color(kFloorColor);
    j.raw("}],\"spheres\":[],\"cylinders\":[],\"lines\":[{\"type\":2,\"pose\":")
        .pose(Vec3::Zero(), Quat::Identity());
    j.raw(",\"thickness\":2,\"scale_invariant\":true,\"points\":[");
    for (int e = 0; e < 12; ++e) {
      // The 12 edges of the box: 4 along each axis.
      const int axis = e / 4, k = e % 4;
      Vec3 p0, p1;
      for (int d = 0, bit = 0; d < 3; ++d) {
        if (d == axis) {
          p0[d] = 0.0;
          p1[d] = a[d];
        } else {
          p0[d] = p1[d] = (k >> bit++) & 1 ? a[d] : 0.0;
        }
      }
      if (e) j.raw(",");
      j.vec3(p0).raw(",").vec3(p1);
    }
    j.raw("],\"color\":").color(kEdgeColor).raw(",\"colors\":[],\"indices\":[]}]");
    j.raw(",\"triangles\":[],\"texts\":[],\"models\":[]}");
    arena_tail_ = after_time(j.str());
  }
  for (std::size_t i = 0; i < spec.obstacles.size(); ++i) {
    const ObstacleSpec& o = spec.obstacles[i];
    const std::string name = "obstacle_" + std::to_string(i);
    // Every obstacle is an entity locked to its frame obstacle_<i>, in which it sits at the
    // origin: /tf moves it at the record rate, so the entity itself is sent on keyframes only.
    // (Posed in `world` and re-sent every frame, the obstacles were half of run.mcap's bytes.)
    const bool mesh =
        o.shape == ShapeKind::Mesh && o.mesh >= 0 && o.mesh < static_cast<int>(spec.meshes.size());
    JsonOut j;
    begin_entity(j, 0, name, name, true, "[]");
    if (mesh) {
      end_entity(j, "triangles",
                 triangle_list(spec.meshes[static_cast<std::size_t>(o.mesh)], kObstacleColor));
    } else {
      JsonOut p;
      p.raw("{\"pose\":").pose(Vec3::Zero(), Quat::Identity());
      primitive_tail(p, o, kObstacleColor);
      end_entity(j, primitive_array(o.shape), p.str());
    }
    obstacle_text_.push_back(after_time(j.str()));
  }
}

McapExporter::~McapExporter() = default;

void McapExporter::write(const RecordedFrame& f) {
  std::lock_guard lock(mutex_);
  for (const TimedContact& c : f.contacts) write_contact(c);
  if (!f.has_state) return;
  const bool keyframe = f.t + 1e-9 >= next_keyframe_t_;
  if (keyframe) {
    while (next_keyframe_t_ <= f.t + 1e-9) next_keyframe_t_ += options_.keyframe_interval_s;
  }
  write_state(f, keyframe);
}

void McapExporter::write_state(const RecordedFrame& f, bool keyframe) {
  const std::uint64_t ns = to_ns(f.t);
  JsonOut& j = *json_;

  // /tf: world -> every body.
  j.clear();
  j.raw("{\"transforms\":[");
  const auto transform = [&](bool first, std::string_view prefix, std::size_t i, const Vec3& p,
                             const Quat& q) {
    if (!first) j.raw(",");
    j.raw("{\"timestamp\":").time(ns).raw(",\"parent_frame_id\":\"world\",\"child_frame_id\":\"");
    j.raw(prefix).integer(static_cast<long long>(i)).raw("\",\"translation\":").vec3(p);
    j.raw(",\"rotation\":").quat(q).raw("}");
  };
  for (std::size_t i = 0; i < f.drones.size(); ++i)
    transform(i == 0, "drone_", i, f.drones[i].p_WB, f.drones[i].q_WB);
  for (std::size_t i = 0; i < f.obstacles.size(); ++i)
    transform(i == 0 && f.drones.empty(), "obstacle_", i, f.obstacles[i].p_WO, f.obstacles[i].q_WO);
  j.raw("]}");
  writer_->add_message(ch_tf_, ns, ns, j.str());

  // /scene/obstacles, on keyframes: the arena (floor and edges) in `world`, and every obstacle
  // locked to its frame, from the entity texts formatted once in the constructor. Entities
  // persist until replaced, so between keyframes /tf alone moves the obstacles.
  if (keyframe) {
    j.clear();
    j.raw("{\"deletions\":[],\"entities\":[");
    j.raw("{\"timestamp\":").time(ns).raw(arena_tail_);
    for (const std::string& e : obstacle_text_) j.raw(",{\"timestamp\":").time(ns).raw(e);
    j.raw("]}");
    writer_->add_message(ch_obstacles_, ns, ns, j.str());
  }

  // /scene/drones: the models, locked to their frames, on keyframes.
  if (keyframe) {
    j.clear();
    j.raw("{\"deletions\":[],\"entities\":[");
    char id[32];
    for (std::size_t i = 0; i < f.drones.size(); ++i) {
      const int n = std::snprintf(id, sizeof id, "drone_%zu", i);
      const std::string_view name(id, static_cast<std::size_t>(n));
      if (i) j.raw(",");
      const std::string& community = spec_.communities[spec_.drones[i].community].name;
      begin_entity(j, ns, name, name, true, pair_metadata({{"community", community}}));
      const VehicleModel& m = spec_.models[static_cast<std::size_t>(spec_.drones[i].model)];
      const bool mesh = m.mesh >= 0 && m.mesh < static_cast<int>(spec_.meshes.size());
      end_entity(j, mesh ? "triangles" : "cylinders", drone_mesh_json_[i]);
    }
    j.raw("]}");
    writer_->add_message(ch_drones_, ns, ns, j.str());
  }

  // /drones/poses.
  j.clear();
  j.raw("{\"timestamp\":").time(ns).raw(",\"frame_id\":\"world\",\"poses\":[");
  for (std::size_t i = 0; i < f.drones.size(); ++i) {
    if (i) j.raw(",");
    j.pose(f.drones[i].p_WB, f.drones[i].q_WB);
  }
  j.raw("]}");
  writer_->add_message(ch_poses_, ns, ns, j.str());

  // /drone_<i>/state.
  for (std::size_t i = 0; i < f.drones.size(); ++i) {
    const DroneState& d = f.drones[i];
    const VehicleModel& m = spec_.models[static_cast<std::size_t>(spec_.drones[i].model)];
    j.clear();
    j.raw("{\"timestamp\":").time(ns).raw(",\"t\":").fixed(f.t, 9);
    j.raw(",\"position\":").vec3(d.p_WB).raw(",\"velocity\":").vec3(d.v_WB_W);
    j.raw(",\"setpoint\":").vec3(d.v_setpoint_W).raw(",\"speed\":").fixed(d.v_WB_W.norm(), 6);
    j.raw(",\"setpoint_speed\":").fixed(d.v_setpoint_W.norm(), 6);
    j.raw(",\"angular_velocity_B\":").vec3(d.w_WB_B).raw(",\"rotor_rpm\":[");
    for (std::size_t r = 0; r < m.rotors.size(); ++r) {
      if (r) j.raw(",");
      j.fixed(d.rotor_rpm[r], 2);
    }
    j.raw("],\"rotor_cmd_rpm\":[");
    for (std::size_t r = 0; r < m.rotors.size(); ++r) {
      if (r) j.raw(",");
      j.fixed(d.rotor_cmd_rpm[r], 2);
    }
    const auto st = static_cast<std::size_t>(d.status);
    j.raw("],\"status\":").integer(static_cast<long long>(st)).raw(",\"status_name\":\"");
    j.raw(st < std::size(kStatusNames) ? kStatusNames[st] : "unknown").raw("\",\"reached\":");
    j.boolean(d.reached).raw(",\"disarmed\":").boolean(d.disarmed).raw("}");
    writer_->add_message(ch_state_[i], ns, ns, j.str());
  }
}

void McapExporter::write_contact(const TimedContact& c) {
  const std::uint64_t ns = to_ns(c.t);
  const auto body = [&](bool drone, int i) -> std::string {
    if (i < 0) return "the arena";
    if (drone && i < static_cast<int>(body_name_.size()))
      return body_name_[static_cast<std::size_t>(i)];
    return (drone ? "drone " : "obstacle ") + std::to_string(i);
  };
  std::string a, b;
  int level = 3;  // WARNING: a drone touched something
  switch (c.e.kind) {
    case ContactKind::DroneObstacle:
      a = body(true, c.e.a);
      b = body(false, c.e.b);
      break;
    case ContactKind::DroneDrone:
      a = body(true, c.e.a);
      b = body(true, c.e.b);
      break;
    case ContactKind::DroneArena:
      a = body(true, c.e.a);
      b = body(false, -1);
      break;
    case ContactKind::ObstacleObstacle:
      a = body(false, c.e.a);
      b = body(false, c.e.b);
      level = 2;  // INFO: obstacles bounce by design
      break;
    case ContactKind::ObstacleArena:
      a = body(false, c.e.a);
      b = body(false, -1);
      level = 2;
      break;
  }
  JsonOut& j = *json_;
  j.clear();
  j.raw("{\"timestamp\":").time(ns).raw(",\"level\":").integer(level).raw(",\"message\":");
  j.string(std::string(to_string(c.e.kind)) + ": " + a + " touched " + b);
  j.raw(",\"name\":\"cmasim.contacts\",\"file\":").string(spec_.file).raw(",\"line\":0}");
  writer_->add_message(ch_contacts_, ns, ns, j.str());
}

void McapExporter::add_image(int camera, double t, const std::vector<std::uint8_t>& png) {
  std::lock_guard lock(mutex_);
  if (finished_ || camera < 0 || camera >= static_cast<int>(ch_camera_.size())) return;
  add_png(ch_camera_[static_cast<std::size_t>(camera)],
          "camera_" + options_.cameras[static_cast<std::size_t>(camera)], t, png);
}

void McapExporter::add_depth_image(int sensor, double t, const std::vector<std::uint8_t>& png) {
  std::lock_guard lock(mutex_);
  if (finished_ || sensor < 0 || sensor >= static_cast<int>(ch_depth_.size())) return;
  add_png(ch_depth_[static_cast<std::size_t>(sensor)],
          "sensor_" + options_.depth_sensors[static_cast<std::size_t>(sensor)], t, png);
}

void McapExporter::add_png(std::uint16_t channel, const std::string& frame_id, double t,
                           const std::vector<std::uint8_t>& png) {
  const std::uint64_t ns = to_ns(t);
  JsonOut& j = *image_json_;
  j.clear();
  j.raw("{\"timestamp\":").time(ns).raw(",\"frame_id\":");
  j.string(frame_id).raw(",\"data\":\"");
  append_base64(j.str(), png.data(), png.size());
  j.raw("\",\"format\":\"png\"}");
  writer_->add_message(channel, ns, ns, j.str());
}

void McapExporter::finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  writer_->finish();
}

}  // namespace cmasim::exports
