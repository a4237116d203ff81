#include "common/vouch.hpp"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <sys/random.h>

#include <stdexcept>

namespace swarm::vouch {

std::string hex(const unsigned char* v, std::size_t n) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    out += kDigits[v[i] >> 4];
    out += kDigits[v[i] & 15];
  }
  return out;
}

std::string tag(const std::string& secret, const std::vector<std::string>& fields) {
  std::string message;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) message += '\n';
    message += fields[i];
  }
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (!HMAC(EVP_sha256(), secret.data(), static_cast<int>(secret.size()),
            reinterpret_cast<const unsigned char*>(message.data()), message.size(), md, &len)) {
    throw std::runtime_error("HMAC-SHA256 failed");
  }
  return hex(md, len);
}

bool same(const std::string& a, const std::string& b) {
  return a.size() == b.size() && CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

std::string new_secret() {
  unsigned char b[32];
  std::size_t got = 0;
  while (got < sizeof b) {
    const ssize_t n = getrandom(b + got, sizeof b - got, 0);
    if (n <= 0) throw std::runtime_error("getrandom failed: no secret for the run");
    got += static_cast<std::size_t>(n);
  }
  return hex(b, sizeof b);
}

}  // namespace swarm::vouch
