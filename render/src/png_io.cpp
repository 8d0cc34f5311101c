// PNG through libpng's simplified API-free core: explicit setjmp error handling, no C++ objects
// with destructors between setjmp and a possible longjmp.
#include "cmasim/render/png_io.hpp"

#include <fcntl.h>
#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "cmasim/render/render_error.hpp"

namespace cmasim::render {
namespace {

// libpng's default handlers print "libpng error: Write Error" on stderr: the caller reports the
// failure itself, with the file's name and the reason (errno, e.g. "No space left on device").
void silent_error(png_structp png, png_const_charp) {
  png_longjmp(png, 1);
}
void silent_warning(png_structp, png_const_charp) {}

// Returns nullptr on success, else why it failed (static storage).
const char* write_rows(FILE* fp, int width, int height, const std::uint8_t* rgba,
                       PngEncoding encoding, png_bytep* rows) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, silent_error, silent_warning);
  if (png == nullptr) return "out of memory";
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return "out of memory";
  }
  errno = 0;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    // A failed fwrite (the usual cause: a full disk) left errno set.
    return errno != 0 ? std::strerror(errno) : "libpng write error";
  }
  png_init_io(png, fp);
  png_set_compression_level(png, encoding.zlib_level);
  png_set_filter(png, 0,
                 encoding.filter == PngEncoding::Filter::Sub ? PNG_FILTER_SUB : PNG_FILTER_NONE);
  // RGB files from RGBA rows: every image here is opaque, and an alpha channel only makes
  // viewers draw a checkerboard where a renderer left alpha below 1. libpng drops the filler.
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  for (int y = 0; y < height; ++y) {
    rows[y] = const_cast<png_bytep>(rgba + static_cast<std::size_t>(y) * width * 4);
  }
  png_write_info(png, info);
  png_set_filler(png, 0, PNG_FILLER_AFTER);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return nullptr;
}

const char* read_rows(FILE* fp, RgbaImage* out) {
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, silent_error, silent_warning);
  if (png == nullptr) return "out of memory";
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return "out of memory";
  }
  // `rows` is raw memory so that a longjmp skips no destructor.
  png_bytep* rows = nullptr;
  if (setjmp(png_jmpbuf(png))) {
    std::free(rows);
    png_destroy_read_struct(&png, &info, nullptr);
    return "not a valid PNG file";
  }
  png_init_io(png, fp);
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
  if (w == 0 || h == 0 || w > 16384 || h > 16384) png_error(png, "bad size");
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != static_cast<std::size_t>(w) * 4) png_error(png, "format");
  out->resize(static_cast<int>(w), static_cast<int>(h));
  rows = static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * h));
  if (rows == nullptr) png_error(png, "out of memory");
  for (png_uint_32 y = 0; y < h; ++y)
    rows[y] = out->rgba.data() + static_cast<std::size_t>(y) * w * 4;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  std::free(rows);
  png_destroy_read_struct(&png, &info, nullptr);
  return nullptr;
}

}  // namespace

void write_png(const OutputDir& dir, const std::string& name, int width, int height,
               const std::uint8_t* rgba, PngEncoding encoding) {
  const std::string path = dir.display(name);
  if (width <= 0 || height <= 0 || rgba == nullptr) {
    throw RenderError("cannot write " + path + ": empty image");
  }
  const std::string tmp = name + ".tmp";
  int fd = -1;
  try {
    fd = dir.create(tmp);  // exclusive, and never through a link
  } catch (const std::exception& e) {
    throw RenderError(e.what());
  }
  FILE* fp = ::fdopen(fd, "wb");
  if (fp == nullptr) {
    const int e = errno;
    ::close(fd);
    ::unlinkat(dir.fd(), tmp.c_str(), 0);
    throw RenderError("cannot write " + path + ": " + std::strerror(e));
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  const char* err = write_rows(fp, width, height, rgba, encoding, rows.data());
  const bool flushed = std::fflush(fp) == 0;
  const int saved_errno = errno;
  const bool closed = std::fclose(fp) == 0;
  if (err != nullptr || !flushed || !closed) {
    ::unlinkat(dir.fd(), tmp.c_str(), 0);
    throw RenderError("cannot write " + path + ": " +
                      (err != nullptr ? err : std::strerror(saved_errno)));
  }
  if (::renameat(dir.fd(), tmp.c_str(), dir.fd(), name.c_str()) != 0) {
    const int e = errno;
    ::unlinkat(dir.fd(), tmp.c_str(), 0);
    throw RenderError("cannot write " + path + ": " + std::strerror(e));
  }
}

void write_png(const std::string& path, int width, int height, const std::uint8_t* rgba,
               PngEncoding encoding) {
  const std::filesystem::path p(path);
  const std::string folder = p.parent_path().empty() ? "." : p.parent_path().string();
  OutputDir dir;
  try {
    dir = OutputDir::open_existing(folder);  // a picture's folder must exist; none is made
  } catch (const std::exception& e) {
    throw RenderError(e.what());
  }
  write_png(dir, p.filename().string(), width, height, rgba, encoding);
}

std::vector<std::uint8_t> encode_png(int width, int height, const std::uint8_t* rgba,
                                     PngEncoding encoding) {
  if (width <= 0 || height <= 0 || rgba == nullptr)
    throw RenderError("cannot encode an empty image");
  char* data = nullptr;
  std::size_t size = 0;
  FILE* fp = ::open_memstream(&data, &size);
  if (fp == nullptr) throw RenderError(std::string("cannot encode a PNG: ") + std::strerror(errno));
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  const char* err = write_rows(fp, width, height, rgba, encoding, rows.data());
  std::fclose(fp);
  std::vector<std::uint8_t> out;
  if (err == nullptr) out.assign(data, data + size);
  std::free(data);
  if (err != nullptr) throw RenderError(std::string("cannot encode a PNG: ") + err);
  return out;
}

RgbaImage read_png(const std::string& path) {
  FILE* fp = std::fopen(path.c_str(), "rb");
  if (fp == nullptr) throw RenderError("cannot read " + path + ": " + std::strerror(errno));
  RgbaImage image;
  const char* err = read_rows(fp, &image);
  std::fclose(fp);
  if (err != nullptr) throw RenderError("cannot read " + path + ": " + err);
  return image;
}

}  // namespace cmasim::render
