#include "cell_id.hpp"

#include <openssl/evp.h>

namespace cmasim::sweep {

std::string sha256_hex(const std::string& bytes) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_Digest(bytes.data(), bytes.size(), md, &len, EVP_sha256(), nullptr);
  static const char* hex = "0123456789abcdef";
  std::string s;
  for (unsigned i = 0; i < len; ++i) s += hex[md[i] >> 4], s += hex[md[i] & 15];
  return s;
}

std::string cell_hash(const std::string& world,
                      const std::vector<std::pair<std::string, std::string>>& params,
                      std::uint64_t seed) {
  std::string id = "cmasim-sweep-cell-1\n" + std::to_string(world.size()) + ":" + world + "\n";
  for (const auto& [k, v] : params)
    id += std::to_string(k.size()) + ":" + k + "=" + std::to_string(v.size()) + ":" + v + "\n";
  id += "seed=" + std::to_string(seed) + "\n";
  return sha256_hex(id).substr(0, 16);
}

}  // namespace cmasim::sweep
