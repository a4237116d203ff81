#include "launcher/security.hpp"

#include <dds/dds.h>
#include <dlfcn.h>
#include <fcntl.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/sha.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <memory>
#include <stdexcept>

namespace swarm::launcher::security {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& what) {
  char buf[256] = "";
  const unsigned long e = ERR_get_error();
  if (e != 0) ERR_error_string_n(e, buf, sizeof buf);
  ERR_clear_error();
  throw std::runtime_error("run PKI: " + what + (e != 0 ? std::string(": ") + buf : std::string()));
}

struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct CertFree {
  void operator()(X509* x) const { X509_free(x); }
};
struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
};
struct P7Free {
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
using Key = std::unique_ptr<EVP_PKEY, KeyFree>;
using Cert = std::unique_ptr<X509, CertFree>;
using Bio = std::unique_ptr<BIO, BioFree>;

// ECDSA P-256: Cyclone's builtin authentication takes RSA-2048 or P-256 keys;
// a P-256 key takes well under a millisecond to make (an RSA one tens of them).
Key new_key() {
  Key k(EVP_EC_gen("P-256"));
  if (!k) fail("EC key generation");
  return k;
}

void add_ext(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (!ext || !X509_add_ext(cert, ext, -1)) fail(std::string("certificate extension ") + value);
  X509_EXTENSION_free(ext);
}

struct NameFree {
  void operator()(X509_NAME* n) const { X509_NAME_free(n); }
};
using Name = std::unique_ptr<X509_NAME, NameFree>;

/// O=swarm run,CN=cn (and OU=handshake order K when order > 0).
Name subject_name(const std::string& cn, long order) {
  Name name(X509_NAME_new());
  auto add = [&](const char* field, const std::string& value) {
    if (!name || !X509_NAME_add_entry_by_txt(name.get(), field, MBSTRING_ASC,
                                             reinterpret_cast<const unsigned char*>(value.c_str()), -1, -1, 0)) {
      fail("the subject name of " + cn);
    }
  };
  add("O", "swarm run");
  if (order > 0) add("OU", "handshake order " + std::to_string(order));
  add("CN", cn);
  return name;
}

std::string der_of(X509_NAME* name) {
  unsigned char* p = nullptr;
  const int n = i2d_X509_NAME(name, &p);
  if (n <= 0) fail("i2d_X509_NAME");
  std::string der(reinterpret_cast<const char*>(p), static_cast<std::size_t>(n));
  OPENSSL_free(p);
  return der;
}

/// A certificate for `key` with subject `subject`, signed by issuer (self-signed when null).
Cert new_cert(EVP_PKEY* key, X509_NAME* subject, long serial, X509* issuer, EVP_PKEY* issuer_key) {
  Cert x(X509_new());
  if (!x) fail("X509_new");
  X509_set_version(x.get(), 2);
  ASN1_INTEGER_set(X509_get_serialNumber(x.get()), serial);
  // Valid from a day ago (clocks of other hosts) for ten years.
  X509_gmtime_adj(X509_getm_notBefore(x.get()), -86400L);
  X509_gmtime_adj(X509_getm_notAfter(x.get()), 10L * 365 * 86400);
  X509_set_pubkey(x.get(), key);
  X509_set_subject_name(x.get(), subject);
  X509_NAME* name = X509_get_subject_name(x.get());
  X509_set_issuer_name(x.get(), issuer ? X509_get_subject_name(issuer) : name);
  X509* iss = issuer ? issuer : x.get();
  if (!issuer) {
    add_ext(x.get(), iss, NID_basic_constraints, "critical,CA:TRUE");
    add_ext(x.get(), iss, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
    add_ext(x.get(), iss, NID_subject_key_identifier, "hash");
  } else {
    add_ext(x.get(), iss, NID_basic_constraints, "critical,CA:FALSE");
    add_ext(x.get(), iss, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  if (X509_sign(x.get(), issuer_key ? issuer_key : key, EVP_sha256()) <= 0) fail("signing a certificate");
  return x;
}

std::string subject_of(X509* x) {
  Bio b(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(b.get(), X509_get_subject_name(x), 0, XN_FLAG_RFC2253);
  char* p = nullptr;
  const long n = BIO_get_mem_data(b.get(), &p);
  return std::string(p, static_cast<std::size_t>(n));
}

std::string bio_text(BIO* b) {
  char* p = nullptr;
  const long n = BIO_get_mem_data(b, &p);
  return std::string(p, static_cast<std::size_t>(n));
}

std::string cert_pem(X509* x) {
  Bio b(BIO_new(BIO_s_mem()));
  if (!PEM_write_bio_X509(b.get(), x)) fail("PEM_write_bio_X509");
  return bio_text(b.get());
}

std::string key_pem(EVP_PKEY* k) {
  Bio b(BIO_new(BIO_s_mem()));
  if (!PEM_write_bio_PrivateKey(b.get(), k, nullptr, nullptr, 0, nullptr, nullptr)) fail("PEM_write_bio_PrivateKey");
  return bio_text(b.get());
}

/// S/MIME multipart/signed with the signer's certificate, as `openssl smime -sign -text` makes it.
std::string smime_sign(const std::string& text, X509* signer, EVP_PKEY* key) {
  Bio in(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  std::unique_ptr<PKCS7, P7Free> p7(PKCS7_sign(signer, key, nullptr, in.get(), flags));
  if (!p7) fail("PKCS7_sign");
  Bio out(BIO_new(BIO_s_mem()));
  if (!SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags)) fail("SMIME_write_PKCS7");
  return bio_text(out.get());
}

/// Writes a file readable by its owner only (0600), whatever the umask.
void write_private(const fs::path& p, const std::string& text) {
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) throw std::runtime_error("run PKI: cannot write " + p.string());
  ::fchmod(fd, 0600);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n <= 0) {
      ::close(fd);
      throw std::runtime_error("run PKI: cannot write " + p.string());
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) throw std::runtime_error("run PKI: cannot write " + p.string());
}

std::string utc(std::time_t t) {
  char buf[32];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string domains(int lo, int hi) {
  return "<domains><id_range><min>" + std::to_string(lo) + "</min><max>" + std::to_string(hi) +
         "</max></id_range></domains>";
}

std::string criteria(const char* verb, const std::vector<std::string>& topics, const std::string& partition) {
  std::string s = "        <" + std::string(verb) + ">\n          <topics>";
  for (const auto& t : topics) s += "<topic>" + t + "</topic>";
  s += "</topics>\n          <partitions><partition>" + partition + "</partition></partitions>\n        </" + verb + ">\n";
  return s;
}

}  // namespace

std::array<unsigned char, 6> handshake_prefix(const std::string& subject_der) {
  unsigned char high[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(subject_der.data()), subject_der.size(), high);
  std::array<unsigned char, 6> p{};
  unsigned char hb = 0x80;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i] = static_cast<unsigned char>(hb | high[i] >> 1);
    hb = static_cast<unsigned char>(high[i] << 7);
  }
  return p;
}

namespace {

/// The smallest K >= 1 for which CN=cn with OU=handshake order K has a handshake
/// prefix above `floor`: about as many tries as identities (5 us each), and
/// after 2^18 tries (1.4 s; odds about N / 2^18 for N robots) the best one
/// seen, as the order only saves time.
long order_above(const std::string& cn, const std::array<unsigned char, 6>& floor) {
  long best = 0;
  std::array<unsigned char, 6> best_prefix{};
  for (long k = 1; k <= (1L << 18); ++k) {
    const auto p = handshake_prefix(der_of(subject_name(cn, k).get()));
    if (p > floor) return k;
    if (p > best_prefix) best = k, best_prefix = p;
  }
  return best;
}

}  // namespace

std::string robot_identity(int robot) {
  std::string s = "robot-";
  s += std::to_string(robot);
  return s;
}

std::string pki_dir(const std::string& run_dir) { return (fs::path(run_dir) / "security").string(); }

bool run_secured(const std::string& run_dir) {
  std::error_code ec;
  return fs::exists(fs::path(pki_dir(run_dir)) / "governance.p7s", ec);
}

std::string governance_xml(const Plan& plan) {
  // Every topic of the run: only authenticated participants whose permissions
  // allow it may read or write it; whole RTPS messages are signed (AES-GMAC),
  // payloads encrypted (AES-GCM), discovery and liveliness protected.
  return "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
         "  <domain_access_rules>\n"
         "    <domain_rule>\n"
         "      " + domains(plan.domain_min, plan.domain_max) + "\n"
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>SIGN</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>SIGN</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
         "      <topic_access_rules>\n"
         "        <topic_rule>\n"
         "          <topic_expression>*</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>NONE</metadata_protection_kind>\n"
         "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "        </topic_rule>\n"
         "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
}

std::string permissions_xml(const Plan& plan, const std::string& identity, const std::string& subject) {
  int lo = plan.domain_min, hi = plan.domain_max;
  std::string rules;
  if (identity == kWorld) {
    rules = criteria("publish", {"swarm_frame"}, "r*") +
            criteria("publish", {"swarm_snapshot", "swarm_process", "swarm_fault_reply"}, "") +
            criteria("publish", {"swarm_snapshot"}, "swarm_view") +  // swarm view's poses
            criteria("subscribe", {"swarm_command", "swarm_hello", "swarm_fault"}, "*");
  } else if (identity == kMonitor) {
    lo = hi = plan.domain_min;
    rules = criteria("publish", {"swarm_measures", "swarm_run", "swarm_event"}, "") +
            criteria("subscribe", {"swarm_snapshot"}, "");
  } else if (identity == kLauncher) {
    lo = hi = plan.domain_min;
    rules = criteria("subscribe", {"swarm_process"}, "");
  } else if (identity == kWatcher) {
    lo = hi = plan.domain_min;
    rules = criteria("publish", {"swarm_fault"}, "") +
            criteria("subscribe", {"swarm_fault_reply", "swarm_measures", "swarm_run", "swarm_event"}, "") +
            criteria("subscribe", {"swarm_snapshot"}, "swarm_view");
  } else if (identity.rfind("robot-", 0) == 0) {
    const int robot = std::stoi(identity.substr(6));
    lo = hi = plan.domain_min + robot / std::max(1, plan.shard_size);
    std::string part = "r";
    part += std::to_string(robot);
    // Its hello only in its own partition: the world takes robot i's hello from r<i> alone.
    rules = criteria("publish", {"swarm_command"}, "") + criteria("publish", {"swarm_hello"}, part) +
            criteria("subscribe", {"swarm_frame"}, part);
  } else {
    throw std::runtime_error("run PKI: unknown identity " + identity);
  }
  const std::time_t now = std::time(nullptr);
  return "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
         "  <permissions>\n"
         "    <grant name=\"" + identity + "\">\n"
         "      <subject_name>" + subject + "</subject_name>\n"
         "      <validity><not_before>" + utc(now - 86400) + "</not_before><not_after>" + utc(now + 10L * 365 * 86400) +
         "</not_after></validity>\n"
         "      <allow_rule>\n"
         "        " + domains(lo, hi) + "\n" + rules +
         "      </allow_rule>\n"
         "      <default>DENY</default>\n"
         "    </grant>\n"
         "  </permissions>\n"
         "</dds>\n";
}

void make_run_pki(const std::string& dir_text, const Plan& plan) {
  const fs::path dir(dir_text);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || ::chmod(dir.c_str(), 0700) != 0) throw std::runtime_error("run PKI: cannot make " + dir.string());
  // The CA's key lives only in this process: nobody can issue more identities for this run.
  const Key ca_key = new_key();
  const Cert ca = new_cert(ca_key.get(), subject_name("swarm run CA", 0).get(), 1, nullptr, nullptr);
  write_private(dir / "ca.cert.pem", cert_pem(ca.get()));
  write_private(dir / "governance.p7s", smime_sign(governance_xml(plan), ca.get(), ca_key.get()));
  std::vector<std::string> ids = {kWorld, kMonitor, kLauncher, kWatcher};
  for (int i = 0; i < plan.robots; ++i) ids.push_back(robot_identity(i));
  // Who sends each handshake request (security.hpp): the world above all, the monitor above the launcher and watchers.
  std::vector<Name> names;
  std::array<unsigned char, 6> others{}, below_monitor{};
  for (const auto& id : ids) {
    names.push_back(subject_name(id, 0));
    const auto p = handshake_prefix(der_of(names.back().get()));
    if (id != kWorld && id != kMonitor) others = std::max(others, p);
    if (id == kLauncher || id == kWatcher) below_monitor = std::max(below_monitor, p);
  }
  if (!(handshake_prefix(der_of(names[1].get())) > below_monitor)) {
    names[1] = subject_name(kMonitor, order_above(kMonitor, below_monitor));
  }
  others = std::max(others, handshake_prefix(der_of(names[1].get())));
  if (!(handshake_prefix(der_of(names[0].get())) > others)) names[0] = subject_name(kWorld, order_above(kWorld, others));
  long serial = 2;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::string& id = ids[i];
    const Key k = new_key();
    const Cert c = new_cert(k.get(), names[i].get(), serial++, ca.get(), ca_key.get());
    write_private(dir / (id + ".key.pem"), key_pem(k.get()));
    write_private(dir / (id + ".cert.pem"), cert_pem(c.get()));
    write_private(dir / (id + ".perm.p7s"),
                  smime_sign(permissions_xml(plan, id, subject_of(c.get())), ca.get(), ca_key.get()));
  }
}

std::string plugin_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&dds_create_participant), &info) != 0 && info.dli_fname) {
    const fs::path lib = fs::canonical(info.dli_fname).parent_path();
    std::error_code ec;
    // Debian's libddsc0debian keeps the plugins in a folder of their own.
    for (const fs::path& d : {lib / "libddsc0debian", lib}) {
      if (fs::exists(d / "libdds_security_auth.so", ec)) return d.string();
    }
  }
  return "";
}

std::string security_section(const std::string& dir, const std::string& identity) {
  const std::string plugins = plugin_dir();
  auto lib = [&](const char* name, const char* init, const char* fini) {
    const std::string path = plugins.empty() ? std::string(name) : plugins + "/lib" + name + ".so";
    return std::string("<Library path=\"") + path + "\" initFunction=\"" + init + "\" finalizeFunction=\"" + fini + "\"/>";
  };
  const std::string f = "file:" + dir + "/";
  return "    <Security>\n"
         "      <Authentication>\n"
         "        " + lib("dds_security_auth", "init_authentication", "finalize_authentication") + "\n"
         "        <IdentityCA>" + f + "ca.cert.pem</IdentityCA>\n"
         "        <IdentityCertificate>" + f + identity + ".cert.pem</IdentityCertificate>\n"
         "        <PrivateKey>" + f + identity + ".key.pem</PrivateKey>\n"
         "      </Authentication>\n"
         "      <AccessControl>\n"
         "        " + lib("dds_security_ac", "init_access_control", "finalize_access_control") + "\n"
         "        <PermissionsCA>" + f + "ca.cert.pem</PermissionsCA>\n"
         "        <Governance>" + f + "governance.p7s</Governance>\n"
         "        <Permissions>" + f + identity + ".perm.p7s</Permissions>\n"
         "      </AccessControl>\n"
         "      <Cryptographic>\n"
         "        " + lib("dds_security_crypto", "init_crypto", "finalize_crypto") + "\n"
         "      </Cryptographic>\n"
         "    </Security>\n";
}

std::string with_security(const std::string& xml, const std::string& section) {
  if (section.empty()) return xml;
  std::string out;
  const std::string end = "  </Domain>";
  std::size_t from = 0;
  for (;;) {
    const std::size_t at = xml.find(end, from);
    if (at == std::string::npos) break;
    out += xml.substr(from, at - from) + section;
    from = at;
    out += end;
    from += end.size();
  }
  return out + xml.substr(from);
}

}  // namespace swarm::launcher::security
