#pragma once
// The one exception type of the renderer: a missing ffmpeg, an unwritable file, a GL failure.
// Callers (the CLI) turn it into a message and an exit code.
#include <stdexcept>
#include <string>

namespace cmasim::render {

class RenderError : public std::runtime_error {
 public:
  explicit RenderError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace cmasim::render
