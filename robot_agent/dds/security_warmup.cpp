#include "robot_agent/dds/security_warmup.hpp"

#include <dds/dds.h>
#include <dlfcn.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <cstdio>
#include <filesystem>

namespace swarm::agent {
namespace {

namespace fs = std::filesystem;

/// Cyclone's plugins, where the launcher names them (launcher/security.cpp's plugin_dir): next to libddsc.
void load_plugins() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&dds_create_participant), &info) == 0 || !info.dli_fname) return;
  std::error_code ec;
  const fs::path lib = fs::canonical(info.dli_fname, ec).parent_path();
  if (ec) return;
  for (const fs::path& d : {lib / "libddsc0debian", lib}) {
    if (!fs::exists(d / "libdds_security_auth.so", ec)) continue;
    for (const char* name : {"libdds_security_auth.so", "libdds_security_ac.so", "libdds_security_crypto.so"}) {
      (void)dlopen((d / name).c_str(), RTLD_NOW | RTLD_GLOBAL);  // kept: the robots' dlopen finds it
    }
    return;
  }
}

X509* read_cert(const fs::path& p) {
  FILE* f = std::fopen(p.c_str(), "r");
  if (!f) return nullptr;
  X509* x = PEM_read_X509(f, nullptr, nullptr, nullptr);
  std::fclose(f);
  return x;
}

/// An S/MIME document of the run verified against its CA, as the access control plugin does.
void verify_smime(const fs::path& p, X509* ca) {
  BIO* in = BIO_new_file(p.c_str(), "r");
  if (!in) return;
  BIO* content = nullptr;
  PKCS7* p7 = SMIME_read_PKCS7(in, &content);
  X509_STORE* store = X509_STORE_new();
  BIO* out = BIO_new(BIO_s_mem());
  if (p7 && store && X509_STORE_add_cert(store, ca)) (void)PKCS7_verify(p7, nullptr, store, content, out, PKCS7_TEXT);
  BIO_free(out);
  X509_STORE_free(store);
  PKCS7_free(p7);
  BIO_free(content);
  BIO_free(in);
}

/// A signature, an ECDH agreement and an AES-GCM encryption with robot-0's key, as one handshake and one sample take.
void use_key(const fs::path& key_file) {
  FILE* f = std::fopen(key_file.c_str(), "r");
  if (!f) return;
  EVP_PKEY* key = PEM_read_PrivateKey(f, nullptr, nullptr, nullptr);
  std::fclose(f);
  if (!key) return;
  unsigned char sig[256];
  std::size_t sig_len = sizeof sig;
  EVP_MD_CTX* md = EVP_MD_CTX_new();
  if (md && EVP_DigestSignInit(md, nullptr, EVP_sha256(), nullptr, key) == 1) {
    (void)EVP_DigestSign(md, sig, &sig_len, reinterpret_cast<const unsigned char*>("warm-up"), 7);
  }
  EVP_MD_CTX_free(md);
  EVP_PKEY* eph = EVP_EC_gen("P-256");
  EVP_PKEY_CTX* derive = eph ? EVP_PKEY_CTX_new(eph, nullptr) : nullptr;
  unsigned char secret[64];
  std::size_t secret_len = sizeof secret;
  if (derive && EVP_PKEY_derive_init(derive) == 1 && EVP_PKEY_derive_set_peer(derive, key) == 1) {
    (void)EVP_PKEY_derive(derive, secret, &secret_len);
  }
  EVP_PKEY_CTX_free(derive);
  EVP_PKEY_free(eph);
  EVP_CIPHER_CTX* c = EVP_CIPHER_CTX_new();
  unsigned char out[32];
  int n = 0;
  const unsigned char iv[12] = {};
  if (c && EVP_EncryptInit_ex(c, EVP_aes_256_gcm(), nullptr, secret, iv) == 1) {
    (void)EVP_EncryptUpdate(c, out, &n, secret, 16);
  }
  EVP_CIPHER_CTX_free(c);
  EVP_PKEY_free(key);
}

}  // namespace

void warm_up_security(const std::string& pki_dir) {
  load_plugins();
  const fs::path dir(pki_dir);
  X509* ca = read_cert(dir / "ca.cert.pem");
  X509* cert = read_cert(dir / "robot-0.cert.pem");
  if (ca && cert) {
    X509_STORE* store = X509_STORE_new();
    X509_STORE_CTX* ctx = X509_STORE_CTX_new();
    if (store && ctx && X509_STORE_add_cert(store, ca) && X509_STORE_CTX_init(ctx, store, cert, nullptr) == 1) {
      (void)X509_verify_cert(ctx);
    }
    X509_STORE_CTX_free(ctx);
    X509_STORE_free(store);
    verify_smime(dir / "governance.p7s", ca);
    verify_smime(dir / "robot-0.perm.p7s", ca);
    use_key(dir / "robot-0.key.pem");
  }
  X509_free(cert);
  X509_free(ca);
}

}  // namespace swarm::agent
