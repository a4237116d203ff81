// DDS Security for a run (OMG DDS Security 1.1 with Cyclone DDS's builtin
// plugins): `swarm run` makes the run's own certificate authority in memory
// (libcrypto; its private key never touches the disk), an identity (ECDSA
// P-256 key + certificate) and a signed permissions document per participant
// role, and one signed governance document. Everything lands in
// RUN_DIR/security/ (folder 0700, files 0600); the Cyclone configuration of
// each role gets a <Security> section pointing there.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace swarm::launcher::security {

/// Identities of a run: the world, the monitor, the launchers (they read
/// process orders), the watchers (swarm watch, swarm fault) and robot-<i> for each agent.
inline const char* const kWorld = "world";
inline const char* const kMonitor = "monitor";
inline const char* const kLauncher = "launcher";
inline const char* const kWatcher = "watcher";
std::string robot_identity(int robot);

/// What the run's PKI covers: DDS domains domain_min..domain_max, robots 0..robots-1.
struct Plan {
  int domain_min = 0;
  int domain_max = 0;
  int robots = 0;
  int shard_size = 32;  ///< robot i's agent is on domain domain_min + i / shard_size
};

/// The governance document (unsigned XML) for the run's domains.
std::string governance_xml(const Plan& plan);

/// The permissions document (unsigned XML) of `identity` with certificate subject `subject` (RFC 2253).
std::string permissions_xml(const Plan& plan, const std::string& identity, const std::string& subject);

/// The first 6 bytes of the GUID prefix that Cyclone's builtin authentication
/// gives a participant whose certificate subject has this DER encoding
/// (get_adjusted_participant_guid: SHA-256 of the subject, shifted right by one
/// bit under a leading 1). Of two participants, the one whose prefix is lower
/// sends the handshake request.
std::array<unsigned char, 6> handshake_prefix(const std::string& subject_der);

/// Makes dir (mode 0700) and writes ca.cert.pem, governance.p7s and, for every
/// identity NAME of the plan, NAME.cert.pem, NAME.key.pem and NAME.perm.p7s (all 0600).
/// Subjects are CN=NAME,O=swarm run; the world's and the monitor's may carry
/// OU=handshake order K, the K chosen so that the world's handshake prefix is
/// above every other identity's and the monitor's above the launcher's and the
/// watcher's: then the participant that learns of the other last (an agent,
/// the monitor, a launcher, a watcher: each finds the world through the
/// world's answer to its own discovery message) sends the handshake request,
/// which the other, that already knows it, cannot drop (Cyclone 0.10 resends
/// a dropped handshake message only after 1 s).
/// Throws std::runtime_error naming what failed.
void make_run_pki(const std::string& dir, const Plan& plan);

/// True when the run folder holds a run PKI (RUN_DIR/security/governance.p7s).
bool run_secured(const std::string& run_dir);

/// The folder of the run's PKI.
std::string pki_dir(const std::string& run_dir);

/// The <Security> section for `identity` with the PKI in `dir` (absolute);
/// `identity` may be an environment reference such as "${SWARM_IDENTITY}",
/// which Cyclone expands when it reads the configuration.
std::string security_section(const std::string& dir, const std::string& identity);

/// `xml` (a <CycloneDDS> configuration) with `section` in each of its <Domain>s.
std::string with_security(const std::string& xml, const std::string& section);

/// The directory that holds Cyclone's security plugins (libdds_security_auth.so ...), found next to libddsc.
std::string plugin_dir();

}  // namespace swarm::launcher::security
