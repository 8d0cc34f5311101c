// TUM trajectory files (see tum_exporter.hpp).
#include "cmasim/export/tum_exporter.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace cmasim::exports {
namespace {

// Appended to a file once a body's buffer holds this much: few system calls, bounded memory
// (about 4 KiB per body however many bodies).
constexpr std::size_t kFlushBytes = 4096;

// A file-safe stem, at most kMaxStem bytes: with "drone_" and "_<id>.txt.partial" it stays below
// the 255-byte name limit however long the community's name is.
constexpr std::size_t kMaxStem = 200;

std::string safe_stem(const std::string& s) {
  std::string out;
  for (char c : s.substr(0, kMaxStem)) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_';
    out.push_back(ok ? c : '_');
  }
  return out.empty() ? "community" : out;
}

void append_line(std::string& buf, double t, const Vec3& p, const Quat& q) {
  char line[256];
  const int n = std::snprintf(line, sizeof line, "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", t,
                              p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
  buf.append(line, static_cast<std::size_t>(n));
}

}  // namespace

// Drone files start with "drone_" and obstacle files with "obstacle_": whatever a community is
// called (even "obstacle"), a drone's file never takes an obstacle's name. Among drones the names
// differ too, as the id (the drone's index, digits only) ends each one.
std::string TumExporter::drone_file(const WorldSpec& spec, int i) {
  const int c = spec.drones[static_cast<std::size_t>(i)].community;
  return "drone_" + safe_stem(spec.communities[static_cast<std::size_t>(c)].name) + "_" +
         std::to_string(i) + ".txt";
}

std::string TumExporter::obstacle_file(int i) {
  return "obstacle_" + std::to_string(i) + ".txt";
}

TumExporter::TumExporter(const WorldSpec& spec, const OutputDir& out) : dir_(out.subdir("tum")) {
  // Files of an earlier run (another world may have had other bodies) must not sit beside these.
  dir_.clear(".txt");
  dir_.clear(".txt.partial");
  for (std::size_t i = 0; i < spec.drones.size(); ++i)
    bodies_.push_back({drone_file(spec, static_cast<int>(i)), {}});
  for (std::size_t i = 0; i < spec.obstacles.size(); ++i)
    bodies_.push_back({obstacle_file(static_cast<int>(i)), {}});
  for (Body& b : bodies_) {
    b.buffer.reserve(kFlushBytes + 256);
    ::close(dir_.create(b.name + ".partial"));
  }
}

void TumExporter::flush(Body& b) {
  if (b.buffer.empty()) return;
  // Opened per flush (a world may have 10^5 bodies, more than the open-file limit), relative to
  // tum/'s fd and never through a link.
  const std::string partial = b.name + ".partial";
  const int fd = ::openat(dir_.fd(), partial.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0)
    throw std::runtime_error("cannot open " + dir_.display(partial) + ": " + std::strerror(errno));
  const char* p = b.buffer.data();
  std::size_t n = b.buffer.size();
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) {
      const int e = errno;
      ::close(fd);
      throw std::runtime_error("cannot write " + dir_.display(partial) + ": " + std::strerror(e));
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  ::close(fd);
  b.buffer.clear();
}

void TumExporter::write(const RecordedFrame& f) {
  if (!f.has_state) return;
  const std::size_t nd = f.drones.size();
  for (std::size_t i = 0; i < nd && i < bodies_.size(); ++i) {
    append_line(bodies_[i].buffer, f.t, f.drones[i].p_WB, f.drones[i].q_WB);
    if (bodies_[i].buffer.size() >= kFlushBytes) flush(bodies_[i]);
  }
  for (std::size_t i = 0; i < f.obstacles.size() && nd + i < bodies_.size(); ++i) {
    Body& b = bodies_[nd + i];
    append_line(b.buffer, f.t, f.obstacles[i].p_WO, f.obstacles[i].q_WO);
    if (b.buffer.size() >= kFlushBytes) flush(b);
  }
}

void TumExporter::finish() {
  if (finished_) return;
  finished_ = true;
  // Every file is written whole before any is renamed: a failed write leaves them all .partial,
  // never some under final names that look complete.
  for (Body& b : bodies_) flush(b);
  std::size_t renamed = 0;
  try {
    for (; renamed < bodies_.size(); ++renamed)
      dir_.rename(bodies_[renamed].name + ".partial", bodies_[renamed].name);
  } catch (...) {
    for (std::size_t i = 0; i < renamed; ++i)  // back to .partial, best effort
      ::renameat(dir_.fd(), bodies_[i].name.c_str(), dir_.fd(),
                 (bodies_[i].name + ".partial").c_str());
    throw;
  }
}

}  // namespace cmasim::exports
