#pragma once
/// @file
/// The DDS Security files of one process (deploy/security/README.md) and their checks before a
/// participant uses them: Fast DDS 2.9.1 only logs why a secure participant could not be
/// created, so a process checks its files first and refuses with the file and the reason.

#include <string>

namespace adcs::dds {

/// The files one participant authenticates and is authorised with. All empty: security off.
struct SecurityFiles {
  std::string ca_cert;      ///< the rig CA (PEM): identity CA and permissions CA
  std::string cert;         ///< this process's identity certificate (PEM), issued by ca_cert
  std::string key;          ///< its private key (PEM, unencrypted)
  std::string governance;   ///< the domain governance, S/MIME signed by ca_cert
  std::string permissions;  ///< this role's permissions, S/MIME signed by ca_cert

  bool enabled() const { return !ca_cert.empty(); }
};

/// The roles deploy/security/make-pki.sh makes an identity for.
inline constexpr const char* kSecurityRoles[] = {"plant_sim", "controller", "controller_standby",
                                                 "wheel_bridge", "monitor"};

/// The files of `role` in make-pki.sh's layout under `dir`: dir/ca/cert.pem, dir/governance.p7s,
/// dir/<role>/cert.pem, dir/<role>/key.pem, dir/<role>/permissions.p7s. Throws
/// std::runtime_error when `role` is not one of kSecurityRoles.
SecurityFiles SecurityFilesIn(const std::string& dir, const std::string& role);

/// Checks `files` as Fast DDS's PKI-DH and Access-Permissions plugins will use them, and throws
/// std::runtime_error "DDS Security: <file>: <reason>" at the first that fails: a file missing or
/// unreadable or not PEM/S-MIME; the CA or the certificate expired or not yet valid; the
/// certificate not issued by the CA; the key not the certificate's; a signed document whose
/// signature does not verify against the CA (tampered, or signed by another CA); the permissions
/// granting nothing to the certificate's subject.
void CheckSecurityFiles(const SecurityFiles& files);

}  // namespace adcs::dds
