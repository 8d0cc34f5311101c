#include "scene_json.hpp"

#include <cmath>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <string_view>

#include "csv_reader.hpp"
#include "json_positions.hpp"
#include "printable.hpp"

namespace cmasim::web {
namespace {

// --- the schema -----------------------------------------------------------------------------

enum class Type : std::uint8_t { Object, Array, Number, Integer, String, Bool };

// Where a value goes in Scene (store() below); None: checked only.
enum class Slot : std::uint8_t {
  None,
  Format,
  World,
  Seed,
  Duration,
  RecordRate,
  ArenaSide,
  Community,
  CommunityName,
  CommunityColor,
  CommunityPlanner,
  Drone,
  DroneCommunity,
  DroneRadius,
  Obstacle,
  ObstacleShape,
  ObstacleRadius,
  ObstacleHeight,
  ObstacleSize,
  ObstacleMesh,
  ObstacleStatic,
  Mesh,
  MeshVertex,
  MeshTriangle,
};

struct Schema;
struct Field {
  const char* key;
  const Schema* schema;
  bool required;
};

struct Schema {
  Type type;
  Slot slot = Slot::None;
  double lo = 0.0, hi = 0.0;  // numbers: [lo, hi], or (lo, hi] with lo_open
  bool lo_open = false;
  std::size_t min_items = 0, max_items = 0;  // arrays
  const Schema* items = nullptr;
  const Field* fields = nullptr;  // objects
  std::size_t field_count = 0;
  std::size_t max_bytes = kMaxText;  // strings
};

constexpr std::size_t kAny = std::numeric_limits<std::size_t>::max();

constexpr Schema text(Slot s = Slot::None) {
  return {.type = Type::String, .slot = s};
}
constexpr Schema number(Slot s, double lo, double hi, bool lo_open = false) {
  return {.type = Type::Number, .slot = s, .lo = lo, .hi = hi, .lo_open = lo_open};
}
constexpr Schema integer(Slot s, double lo, double hi) {
  return {.type = Type::Integer, .slot = s, .lo = lo, .hi = hi};
}
constexpr Schema array(const Schema* items, std::size_t min, std::size_t max) {
  return {.type = Type::Array, .min_items = min, .max_items = max, .items = &items[0]};
}
template <std::size_t N>
constexpr Schema object(Slot s, const Field (&fields)[N]) {
  return {.type = Type::Object, .slot = s, .fields = fields, .field_count = N};
}

// What export/src/scene_file.cpp writes (nlohmann's dump: keys in alphabetical order).
constexpr Schema kFormat = text(Slot::Format), kText = text(), kWorld = text(Slot::World);
constexpr Schema kVersion = integer(Slot::None, kSceneVersion, kSceneVersion);
constexpr Schema kSeed = integer(Slot::Seed, 0, 18446744073709551615.0);
constexpr Schema kDuration = number(Slot::Duration, 0.0, 1e12, true);
constexpr Schema kRecordRate = number(Slot::RecordRate, 0.0, 1e5, true);
constexpr Schema kArenaSide = number(Slot::ArenaSide, 0.0, kMaxArenaSide, true);
constexpr Schema kArenaSize = array(&kArenaSide, 3, 3);
constexpr Field kArenaFields[] = {{"size", &kArenaSize, true}};
constexpr Schema kArena = object(Slot::None, kArenaFields);

constexpr Schema kColorPart = number(Slot::CommunityColor, 0.0, 1.0);
constexpr Schema kColor = array(&kColorPart, 3, 3);
constexpr Schema kCommunityName = text(Slot::CommunityName);
constexpr Schema kPlanner = text(Slot::CommunityPlanner);
constexpr Field kCommunityFields[] = {
    {"color", &kColor, true}, {"name", &kCommunityName, true}, {"planner", &kPlanner, true}};
constexpr Schema kCommunity = object(Slot::Community, kCommunityFields);
constexpr Schema kCommunities = array(&kCommunity, 0, kMaxBodies);

constexpr Schema kCoordinate = number(Slot::None, -kMaxCoordinate, kMaxCoordinate);
constexpr Schema kPoint = array(&kCoordinate, 3, 3);
constexpr Schema kDroneCommunity = integer(Slot::DroneCommunity, 0, kMaxBodies);
constexpr Schema kDroneRadius = number(Slot::DroneRadius, 0.0, kMaxArenaSide, true);
constexpr Field kDroneFields[] = {{"community", &kDroneCommunity, true},
                                  {"goal", &kPoint, true},
                                  {"model", &kText, true},
                                  {"radius", &kDroneRadius, true},
                                  {"start", &kPoint, true}};
constexpr Schema kDrone = object(Slot::Drone, kDroneFields);
constexpr Schema kDrones = array(&kDrone, 0, kMaxBodies);

// The obstacle's keys beside shape and static depend on its shape: checked at its end.
constexpr Schema kObstacleShape = text(Slot::ObstacleShape);
constexpr Schema kObstacleRadius = number(Slot::ObstacleRadius, 0.0, kMaxArenaSide, true);
constexpr Schema kObstacleHeight = number(Slot::ObstacleHeight, 0.0, kMaxArenaSide, true);
constexpr Schema kObstacleSide = number(Slot::ObstacleSize, 0.0, kMaxArenaSide, true);
constexpr Schema kObstacleSize = array(&kObstacleSide, 3, 3);
constexpr Schema kObstacleMesh = integer(Slot::ObstacleMesh, 0, kMaxBodies);
constexpr Schema kObstacleStatic = {.type = Type::Bool, .slot = Slot::ObstacleStatic};
constexpr Field kObstacleFields[] = {
    {"height", &kObstacleHeight, false}, {"mesh", &kObstacleMesh, false},
    {"radius", &kObstacleRadius, false}, {"shape", &kObstacleShape, true},
    {"size", &kObstacleSize, false},     {"static", &kObstacleStatic, true}};
enum : std::uint64_t {
  kHeight = 1,
  kMeshKey = 2,
  kRadius = 4,
  kShape = 8,
  kSize = 16,
  kStatic = 32
};
constexpr Schema kObstacle = object(Slot::Obstacle, kObstacleFields);
constexpr Schema kObstacles = array(&kObstacle, 0, kMaxBodies);

constexpr Schema kVertex = number(Slot::MeshVertex, -kMaxCoordinate, kMaxCoordinate);
constexpr Schema kVertices = array(&kVertex, 9, kAny);
constexpr Schema kIndex = integer(Slot::MeshTriangle, 0, 4294967295.0);
constexpr Schema kTriangles = array(&kIndex, 3, kAny);
constexpr Field kMeshFields[] = {{"triangles", &kTriangles, true}, {"vertices", &kVertices, true}};
constexpr Schema kMesh = object(Slot::Mesh, kMeshFields);
constexpr Schema kMeshes = array(&kMesh, 0, kMaxBodies);

constexpr Field kRootFields[] = {
    {"arena", &kArena, true},         {"communities", &kCommunities, true},
    {"drones", &kDrones, true},       {"duration", &kDuration, true},
    {"format", &kFormat, true},       {"meshes", &kMeshes, true},
    {"obstacles", &kObstacles, true}, {"record_rate", &kRecordRate, true},
    {"seed", &kSeed, true},           {"version", &kVersion, true},
    {"world", &kWorld, true},         {"world_file", &kText, true}};
constexpr Schema kRoot = object(Slot::None, kRootFields);

const char* type_name(Type t) {
  switch (t) {
    case Type::Object:
      return "an object";
    case Type::Array:
      return "a list";
    case Type::Number:
      return "a number";
    case Type::Integer:
      return "an integer";
    case Type::String:
      return "a string";
    case Type::Bool:
      return "true or false";
  }
  return "?";
}

// --- the SAX handler ------------------------------------------------------------------------

using json = nlohmann::json;

class SceneReader : public json::json_sax_t {
 public:
  SceneReader(JsonInput& in, const std::string& path, std::size_t max_values, Scene& scene,
              std::vector<std::string>& problems)
      : in_(in), path_(path), max_values_(max_values), scene_(scene), problems_(problems) {}

  bool null() override { return scalar("null", nullptr); }
  bool boolean(bool v) override {
    Value x{.type = Type::Bool, .boolean = v};
    return scalar("true or false", &x);
  }
  bool number_integer(json::number_integer_t v) override {
    Value x{.type = Type::Integer, .number = static_cast<double>(v), .integer = v};
    x.exact = true;
    return scalar("an integer", &x);
  }
  bool number_unsigned(json::number_unsigned_t v) override {
    Value x{.type = Type::Integer, .number = static_cast<double>(v), .unsigned_value = v};
    x.is_unsigned = x.exact = true;
    return scalar("an integer", &x);
  }
  bool number_float(json::number_float_t v, const json::string_t&) override {
    Value x{.type = Type::Number, .number = v};
    return scalar("a number", &x);
  }
  bool string(json::string_t& v) override {
    Value x{.type = Type::String, .text = &v};
    return scalar("a string", &x);
  }
  bool binary(json::binary_t&) override { return scalar("binary data", nullptr); }
  bool start_object(std::size_t) override { return open(Type::Object); }
  bool start_array(std::size_t) override { return open(Type::Array); }
  bool key(json::string_t& k) override {
    Frame& f = stack_.back();
    f.key = printable(k, 64);
    f.pending = nullptr;
    if (!f.schema) return true;
    for (std::size_t i = 0; i < f.schema->field_count; ++i) {
      if (k != f.schema->fields[i].key) continue;
      if (f.seen & (std::uint64_t{1} << i))
        return problem(in_.token(), "'" + f.key + "' given twice");
      f.seen |= std::uint64_t{1} << i;
      f.pending = f.schema->fields[i].schema;
      return true;
    }
    return problem(in_.token(), "unknown key '" + f.key + "' (scene.json has no such key)");
  }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    // "[json.exception.parse_error.101] parse error at line 1, column 9: syntax error ...":
    // the position is ours (line and column, not nlohmann's count); the text after it is kept.
    std::string what = e.what();
    const std::size_t at = what.find(": ", what.find("column"));
    if (at != std::string::npos) what = what.substr(at + 2);
    if (!in_.error().empty()) what = "cannot read on: " + in_.error();
    stack_.clear();  // the key path of where the parser stopped would mislead
    problem(in_.here(),
            "not valid JSON: " + printable(what, 200) +
                (in_.peek() < 0 ? " (truncated? the run did not finish writing it)" : ""));
    return false;
  }

  // After the parse: the checks across objects.
  void cross_check() {
    for (std::size_t i = 0; i < scene_.drones.size(); ++i) {
      const SceneDrone& d = scene_.drones[i];
      if (d.community >= 0 && d.community >= static_cast<long long>(scene_.communities.size()))
        problem(d.community_at, "drones[" + std::to_string(i) + "].community: community " +
                                    std::to_string(d.community) + " does not exist (" +
                                    std::to_string(scene_.communities.size()) + " communities)");
    }
    for (std::size_t i = 0; i < scene_.obstacles.size(); ++i) {
      const SceneObstacle& o = scene_.obstacles[i];
      if (o.mesh >= 0 && o.mesh >= static_cast<long long>(scene_.meshes.size()))
        problem(o.mesh_at, "obstacles[" + std::to_string(i) + "].mesh: mesh " +
                               std::to_string(o.mesh) + " does not exist (" +
                               std::to_string(scene_.meshes.size()) + " meshes)");
    }
  }

 private:
  struct Value {
    Type type;
    bool boolean = false;
    double number = 0.0;
    long long integer = 0;
    std::uint64_t unsigned_value = 0;
    const std::string* text = nullptr;
    bool is_unsigned = false, exact = false;
  };
  struct Frame {
    const Schema* schema;  // null: a value that is reported already, skipped to its end
    Where at;
    std::size_t items = 0;
    std::uint64_t seen = 0;
    const Schema* pending = nullptr;  // objects: the schema of the value after the last key
    std::string key;                  // objects: the last key
  };

  // The schema the next value must meet (null: skip it), its index in an enclosing list.
  const Schema* expected(bool& skip) {
    skip = false;
    if (stack_.empty()) return done_ ? nullptr : &kRoot;
    Frame& f = stack_.back();
    if (!f.schema) {
      skip = true;
      return nullptr;
    }
    if (f.schema->type == Type::Object) {
      skip = f.pending == nullptr;
      return f.pending;
    }
    ++f.items;
    if (f.items > f.schema->max_items) {
      if (f.items == f.schema->max_items + 1)
        problem(in_.token(), "more than " + std::to_string(f.schema->max_items) + " items");
      skip = true;
      return nullptr;
    }
    return f.schema->items;
  }

  bool count() {
    if (++values_ <= max_values_) return true;
    problem(in_.token(), "more than " + std::to_string(max_values_) +
                             " values: more than a replay page holds (docs/replay.md)");
    return false;
  }

  bool scalar(const char* got, const Value* v) {
    if (!count()) return false;
    bool skip = false;
    const Schema* s = expected(skip);
    if (skip) return !full();
    const Where at = in_.token();
    if (!s) return problem(at, "more than one JSON value");
    const bool fits =
        v && (v->type == s->type || (s->type == Type::Number && v->type == Type::Integer));
    if (!fits) return problem(at, std::string("expected ") + type_name(s->type) + ", got " + got);
    if (s->type == Type::Number || s->type == Type::Integer) {
      const double x = v->number;
      if (!std::isfinite(x) || x > s->hi || x < s->lo || (s->lo_open && x <= s->lo))
        return problem(at, "is " + shortest(x) + ", outside " + (s->lo_open ? "(" : "[") +
                               shortest(s->lo) + ", " + shortest(s->hi) + "]");
    }
    if (s->type == Type::String && v->text->size() > s->max_bytes)
      return problem(at, "longer than " + std::to_string(s->max_bytes) + " bytes");
    return store(*s, *v, at);
  }

  bool open(Type type) {
    if (!count()) return false;
    bool skip = false;
    const Schema* s = expected(skip);
    const Where at = in_.token();
    if (!skip && !s) return problem(at, "more than one JSON value");
    if (!skip && s->type != type) {
      problem(at, std::string("expected ") + type_name(s->type) + ", got " + type_name(type));
      s = nullptr;
    }
    if (skip) s = nullptr;
    if (s) begin(*s, at);
    stack_.push_back(Frame{.schema = s, .at = at, .key = {}});
    return !full();
  }

  bool close() {
    Frame f = std::move(stack_.back());
    stack_.pop_back();
    if (stack_.empty()) done_ = true;
    if (!f.schema) return !full();
    const Schema& s = *f.schema;
    if (s.type == Type::Array && f.items < s.min_items)
      problem(f.at, "expected " + (s.min_items == s.max_items ? std::string() : "at least ") +
                        std::to_string(s.min_items) + " items, got " + std::to_string(f.items));
    if (s.type == Type::Object) {
      for (std::size_t i = 0; i < s.field_count; ++i)
        if (s.fields[i].required && !(f.seen & (std::uint64_t{1} << i)))
          problem(f.at, std::string("missing key '") + s.fields[i].key + "'");
      finish(s.slot, f);
    }
    return !full();
  }

  // A container's start: a new element in the scene for the lists of them.
  void begin(const Schema& s, Where at) {
    switch (s.slot) {
      case Slot::Community:
        scene_.communities.emplace_back();
        break;
      case Slot::Drone:
        scene_.drones.emplace_back();
        break;
      case Slot::Obstacle:
        scene_.obstacles.emplace_back().at = at;
        break;
      case Slot::Mesh:
        scene_.meshes.emplace_back().at = at;
        break;
      default:
        break;
    }
  }

  // An object's end: the checks within it.
  void finish(Slot slot, const Frame& f) {
    if (slot == Slot::Obstacle) {
      SceneObstacle& o = scene_.obstacles.back();
      o.keys = f.seen;
      std::uint64_t needs = 0;
      if (o.shape == "sphere")
        needs = kRadius;
      else if (o.shape == "cylinder")
        needs = kRadius | kHeight;
      else if (o.shape == "box")
        needs = kSize;
      else if (o.shape == "mesh")
        needs = kMeshKey;
      else
        return;  // reported at the shape
      for (std::size_t i = 0; i < std::size(kObstacleFields); ++i) {
        const std::uint64_t bit = std::uint64_t{1} << i;
        if ((needs & bit) && !(f.seen & bit))
          problem(f.at, "a " + o.shape + " needs '" + kObstacleFields[i].key + "'");
        if (!(needs & bit) && (f.seen & bit) && bit != kShape && bit != kStatic)
          problem(f.at, "a " + o.shape + " has no '" + kObstacleFields[i].key + "'");
      }
    } else if (slot == Slot::Mesh) {
      const SceneMesh& m = scene_.meshes.back();
      if (m.vertices.size() % 3 != 0)
        problem(m.at, "'vertices' holds " + std::to_string(m.vertices.size()) +
                          " numbers, not x, y, z per vertex");
      if (m.triangles.size() % 3 != 0)
        problem(m.at, "'triangles' holds " + std::to_string(m.triangles.size()) +
                          " indices, not 3 per triangle");
      if (!m.triangles.empty() && m.max_index >= m.vertices.size() / 3)
        problem(m.max_index_at, "vertex " + std::to_string(m.max_index) + " does not exist (" +
                                    std::to_string(m.vertices.size() / 3) + " vertices)");
    }
  }

  // The index of the value in its enclosing list.
  std::size_t index() const { return stack_.back().items - 1; }

  bool store(const Schema& s, const Value& v, Where at) {
    switch (s.slot) {
      case Slot::None:
        break;
      case Slot::Format:
        if (*v.text != "cmasim-scene")
          return problem(at, "not a cmasim scene file ('format' is '" + printable(*v.text) + "')");
        break;
      case Slot::World:
        scene_.world = *v.text;
        break;
      case Slot::Seed:
        scene_.seed = v.is_unsigned ? v.unsigned_value : static_cast<std::uint64_t>(v.integer);
        break;
      case Slot::Duration:
        scene_.duration = v.number;
        break;
      case Slot::RecordRate:
        scene_.record_rate = v.number;
        break;
      case Slot::ArenaSide:
        scene_.arena[index()] = v.number;
        break;
      case Slot::CommunityName:
        scene_.communities.back().name = *v.text;
        break;
      case Slot::CommunityColor:
        scene_.communities.back().color[index()] = v.number;
        break;
      case Slot::CommunityPlanner:
        scene_.communities.back().planner = *v.text;
        break;
      case Slot::DroneCommunity:
        scene_.drones.back().community = static_cast<long long>(v.number);
        scene_.drones.back().community_at = at;
        break;
      case Slot::DroneRadius:
        scene_.drones.back().radius = v.number;
        break;
      case Slot::ObstacleShape:
        scene_.obstacles.back().shape = *v.text;
        if (*v.text != "sphere" && *v.text != "cylinder" && *v.text != "box" && *v.text != "mesh")
          return problem(
              at, "unknown shape '" + printable(*v.text) + "' (sphere, cylinder, box or mesh)");
        break;
      case Slot::ObstacleRadius:
        scene_.obstacles.back().radius = v.number;
        break;
      case Slot::ObstacleHeight:
        scene_.obstacles.back().height = v.number;
        break;
      case Slot::ObstacleSize:
        scene_.obstacles.back().size[index()] = v.number;
        break;
      case Slot::ObstacleMesh:
        scene_.obstacles.back().mesh = static_cast<long long>(v.number);
        scene_.obstacles.back().mesh_at = at;
        break;
      case Slot::ObstacleStatic:
        scene_.obstacles.back().is_static = v.boolean;
        break;
      case Slot::MeshVertex:
        scene_.meshes.back().vertices.push_back(static_cast<float>(v.number));
        break;
      case Slot::MeshTriangle: {
        SceneMesh& m = scene_.meshes.back();
        const auto k = static_cast<std::uint32_t>(v.number);
        if (m.triangles.empty() || k > m.max_index) {
          m.max_index = k;
          m.max_index_at = at;
        }
        m.triangles.push_back(k);
        break;
      }
      case Slot::Community:
      case Slot::Drone:
      case Slot::Obstacle:
      case Slot::Mesh:
        break;
    }
    return !full();
  }

  // The key path of the value being read: "drones[3].radius".
  std::string path() const {
    std::string p;
    for (const Frame& f : stack_) {
      if (!f.schema) break;
      if (f.schema->type == Type::Object) {
        if (f.key.empty()) break;
        p += (p.empty() ? "" : ".") + f.key;
      } else if (f.items > 0) {
        p += "[" + std::to_string(f.items - 1) + "]";
      }
    }
    return p;
  }

  bool problem(Where at, const std::string& what) {
    if (full()) return false;
    const std::string where = path();
    problems_.push_back(path_ + ":" + std::to_string(std::max(1L, at.line)) + ":" +
                        std::to_string(std::max(1L, at.column)) +
                        ": error: " + (where.empty() ? "" : where + ": ") + what);
    return !full();
  }
  bool full() const { return problems_.size() >= kMaxProblems; }

  JsonInput& in_;
  const std::string& path_;
  std::size_t max_values_, values_ = 0;
  Scene& scene_;
  std::vector<std::string>& problems_;
  std::vector<Frame> stack_;
  bool done_ = false;
};

}  // namespace

std::size_t Scene::page_numbers() const {
  std::size_t n = 3 + 3 * communities.size() + 2 * drones.size() + 5 * obstacles.size();
  for (const SceneMesh& m : meshes) n += m.vertices.size() + m.triangles.size();
  return n;
}

bool read_scene(ByteReader& in, const std::string& path, std::size_t max_values, Scene& scene,
                std::vector<std::string>& problems) {
  const std::size_t before = problems.size();
  JsonInput input(in);
  SceneReader reader(input, path, max_values, scene, problems);
  const bool parsed = json::sax_parse(JsonIterator{&input}, JsonIterator{}, &reader);
  // The references are checked whenever the whole file was read, so that every problem is
  // reported at once (a reference that was itself a problem is not stored).
  if (parsed) reader.cross_check();
  return parsed && problems.size() == before;
}

}  // namespace cmasim::web
