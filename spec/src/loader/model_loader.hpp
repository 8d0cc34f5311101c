#pragma once
// Vehicle model files (models/*.yaml): read, validate, and register once per world.
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "cmasim/spec/world_spec.hpp"
#include "loader/mesh_loader.hpp"

namespace cmasim::loader {

// Reads and validates a model from YAML text. Diagnostics name `display_name`; the render
// mesh resolves against `base_dir`. nullopt if anything is wrong (all problems reported).
std::optional<VehicleModel> load_model_text(std::string_view text, const std::string& display_name,
                                            const std::string& base_dir,
                                            const std::string& default_name, MeshCache& meshes,
                                            Diagnostics& diag);

// Names of the shipped models ("crazyflie2", ...), from the embedded files.
std::vector<std::string_view> builtin_model_names();

// Resolves `model:` values of a world to indices into WorldSpec::models, loading each once.
class ModelRegistry {
 public:
  ModelRegistry(std::vector<VehicleModel>& models, MeshCache& meshes, std::string world_dir)
      : models_(&models), meshes_(&meshes), world_dir_(std::move(world_dir)) {}
  // A shipped model name, or a path to a model file relative to the world file. Returns -1
  // and reports (at `at`, in the world file) if it cannot be found; problems inside the model
  // file are reported in that file.
  int get(const std::string& name, const SourceLoc& at, Diagnostics& diag);

 private:
  std::vector<VehicleModel>* models_;
  MeshCache* meshes_;
  std::string world_dir_;
  std::map<std::string, int> index_;  // key: builtin name or resolved path; -1 = failed
};

}  // namespace cmasim::loader
