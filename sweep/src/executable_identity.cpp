#include "cmasim/sweep/executable_identity.hpp"

#include <elf.h>
#include <link.h>

#include <cstring>
#include <fstream>
#include <iterator>

#include "sweep_impl.hpp"

namespace cmasim::sweep {
namespace {

// The first object dl_iterate_phdr reports is the main program.
struct Search {
  std::string hex;
  bool done = false;
};

int scan_object(dl_phdr_info* info, std::size_t, void* data) {
  auto* s = static_cast<Search*>(data);
  if (s->done) return 1;
  s->done = true;
  for (ElfW(Half) i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    if (ph.p_type != PT_NOTE) continue;
    const auto* p = reinterpret_cast<const unsigned char*>(info->dlpi_addr + ph.p_vaddr);
    std::size_t left = ph.p_memsz;
    while (left >= sizeof(ElfW(Nhdr))) {
      ElfW(Nhdr) n;
      std::memcpy(&n, p, sizeof n);
      const std::size_t name_len = (n.n_namesz + 3u) & ~std::size_t{3};
      const std::size_t desc_len = (n.n_descsz + 3u) & ~std::size_t{3};
      const std::size_t size = sizeof n + name_len + desc_len;
      if (size > left) break;
      const auto* name = p + sizeof n;
      const auto* desc = name + name_len;
      if (n.n_type == NT_GNU_BUILD_ID && n.n_namesz == 4 && std::memcmp(name, "GNU", 4) == 0 &&
          n.n_descsz > 0) {
        static const char* digits = "0123456789abcdef";
        for (std::size_t k = 0; k < n.n_descsz; ++k) {
          s->hex += digits[desc[k] >> 4];
          s->hex += digits[desc[k] & 15];
        }
        return 1;
      }
      p += size;
      left -= size;
    }
  }
  return 1;
}

}  // namespace

const std::string& executable_identity() {
  static const std::string id = [] {
    Search s;
    dl_iterate_phdr(scan_object, &s);
    if (!s.hex.empty()) return "gnu-build-id:" + s.hex;
    std::ifstream in("/proc/self/exe", std::ios::binary);
    if (!in) return std::string("unknown");
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return "sha256:" + sha256_hex(bytes);
  }();
  return id;
}

}  // namespace cmasim::sweep
