#include "gl_api.hpp"

#include <dlfcn.h>

#include <string>

#include "cmasim/render/render_error.hpp"

namespace cmasim::render {
namespace {

GlApi load() {
  // RTLD_LOCAL: libOSMesa's symbols serve only these pointers, never another library's lookups.
  void* lib = ::dlopen(CMASIM_OSMESA_SONAME, RTLD_NOW | RTLD_LOCAL);
  if (lib == nullptr) {
    const char* why = ::dlerror();
    throw RenderError(
        std::string("cannot load ") + CMASIM_OSMESA_SONAME +
        " (Debian package libosmesa6), needed to render: " + (why ? why : "unknown error"));
  }
  // Never dlclose()d: Mesa keeps threads and atexit handlers that must outlive every context.
  GlApi api;
  std::string missing;
#define CMASIM_GL_RESOLVE(name)                                         \
  api.name = reinterpret_cast<decltype(api.name)>(::dlsym(lib, #name)); \
  if (api.name == nullptr) missing += std::string(missing.empty() ? "" : ", ") + #name;
  CMASIM_GL_FUNCTIONS(CMASIM_GL_RESOLVE)
#undef CMASIM_GL_RESOLVE
  if (!missing.empty()) {
    throw RenderError(std::string(CMASIM_OSMESA_SONAME) + " lacks " + missing);
  }
  return api;
}

}  // namespace

const GlApi& gl_api() {
  static const GlApi api = load();  // a failed load throws, and the next call tries again
  return api;
}

}  // namespace cmasim::render
