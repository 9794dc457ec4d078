#include "adcs/dds/security_files.h"

#include <openssl/bio.h>
#include <openssl/buffer.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace adcs::dds {
namespace {

template <auto kFree>
struct Deleter {
  template <class T>
  void operator()(T* p) const {
    kFree(p);
  }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO_free_all>>;
using Certificate = std::unique_ptr<X509, Deleter<X509_free>>;
using PrivateKey = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE_free>>;
using StoreContext = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX_free>>;
using Signed = std::unique_ptr<PKCS7, Deleter<PKCS7_free>>;

[[noreturn]] void Refuse(const char* what, const std::string& file, const std::string& reason) {
  throw std::runtime_error(std::string("DDS Security: ") + what + " " + file + ": " + reason);
}

// The reasons OpenSSL queued, oldest first (the queue is left empty).
std::string OpenSslErrors() {
  std::string out;
  for (unsigned long e = ERR_get_error(); e != 0; e = ERR_get_error()) {
    char text[256];
    ERR_error_string_n(e, text, sizeof text);
    out += out.empty() ? "" : "; ";
    out += text;
  }
  return out.empty() ? "no reason given by OpenSSL" : out;
}

std::string MemoryText(BIO* memory) {
  BUF_MEM* buffer = nullptr;
  BIO_get_mem_ptr(memory, &buffer);
  return buffer == nullptr ? std::string() : std::string(buffer->data, buffer->length);
}

Bio OpenFile(const char* what, const std::string& file) {
  if (file.empty()) Refuse(what, "(none)", "no file given");
  std::FILE* f = std::fopen(file.c_str(), "r");
  if (f == nullptr) Refuse(what, file, std::string("cannot be read: ") + std::strerror(errno));
  Bio bio(BIO_new_fp(f, BIO_CLOSE));
  if (bio == nullptr) {
    std::fclose(f);
    Refuse(what, file, "cannot be read: " + OpenSslErrors());
  }
  return bio;
}

std::string TimeText(const ASN1_TIME* time) {
  const Bio memory(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(memory.get(), time);
  return MemoryText(memory.get());
}

Certificate ReadCertificate(const char* what, const std::string& file) {
  const Bio in = OpenFile(what, file);
  Certificate cert(PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr));
  if (cert == nullptr) Refuse(what, file, "not a PEM certificate: " + OpenSslErrors());
  const ASN1_TIME* not_before = X509_get0_notBefore(cert.get());
  const ASN1_TIME* not_after = X509_get0_notAfter(cert.get());
  // X509_cmp_current_time: -1 earlier than now, 1 later, 0 unreadable.
  if (X509_cmp_current_time(not_before) >= 0) {
    Refuse(what, file, "not valid yet: valid from " + TimeText(not_before));
  }
  if (X509_cmp_current_time(not_after) <= 0) {
    Refuse(what, file, "expired: valid until " + TimeText(not_after));
  }
  return cert;
}

// The subject as Fast DDS 2.9.1's PKI-DH prints it for the permissions' subject_name (RFC 2253,
// most specific part first, e.g. "CN=controller,OU=rig,O=adcs-hil").
std::string SubjectOf(const X509* cert) {
  const Bio memory(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(memory.get(), X509_get_subject_name(cert), 0,
                     XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  return MemoryText(memory.get());
}

// The parts of a distinguished name, split at ',' and trimmed: Fast DDS 2.9.1 compares the
// permissions' subject_name with the certificate's part by part, in order.
std::vector<std::string> NameParts(const std::string& name) {
  static constexpr const char* kBlank = " \t\r\n";
  std::vector<std::string> parts;
  for (std::size_t begin = 0;;) {
    const std::size_t end = std::min(name.find(',', begin), name.size());
    const std::string part = name.substr(begin, end - begin);
    const std::size_t first = part.find_first_not_of(kBlank);
    parts.push_back(first == std::string::npos
                        ? std::string()
                        : part.substr(first, part.find_last_not_of(kBlank) - first + 1));
    if (end == name.size()) return parts;
    begin = end + 1;
  }
}

// Every <subject_name> of a permissions document, in order.
std::vector<std::string> GrantedSubjects(const std::string& permissions) {
  static constexpr std::string_view kOpen = "<subject_name>";
  static constexpr std::string_view kClose = "</subject_name>";
  std::vector<std::string> subjects;
  for (std::size_t at = permissions.find(kOpen); at != std::string::npos;
       at = permissions.find(kOpen, at)) {
    at += kOpen.size();
    const std::size_t end = permissions.find(kClose, at);
    if (end == std::string::npos) break;
    subjects.push_back(permissions.substr(at, end - at));
    at = end;
  }
  return subjects;
}

// The content of an S/MIME signed document once its signature verified against `ca` (as Fast
// DDS's Access-Permissions plugin reads governance and permissions: PKCS7_verify, text mode).
std::string VerifiedContent(const char* what, const std::string& file, X509_STORE* ca,
                            const std::string& ca_file) {
  const Bio in = OpenFile(what, file);
  BIO* detached = nullptr;
  const Signed document(SMIME_read_PKCS7(in.get(), &detached));
  const Bio content(detached);
  if (document == nullptr) Refuse(what, file, "not an S/MIME signed document: " + OpenSslErrors());
  const Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(document.get(), nullptr, ca, content.get(), out.get(), PKCS7_TEXT) != 1) {
    Refuse(what, file,
           "its signature does not verify against the CA " + ca_file +
               " (tampered with, or signed by another CA): " + OpenSslErrors());
  }
  return MemoryText(out.get());
}

}  // namespace

SecurityFiles SecurityFilesIn(const std::string& dir, const std::string& role) {
  if (std::find(std::begin(kSecurityRoles), std::end(kSecurityRoles), role) ==
      std::end(kSecurityRoles)) {
    std::string roles;
    for (const char* r : kSecurityRoles) roles += std::string(roles.empty() ? "" : ", ") + r;
    throw std::runtime_error("DDS Security: unknown role '" + role + "' (roles: " + roles + ")");
  }
  const std::filesystem::path base(dir);
  return SecurityFiles{(base / "ca" / "cert.pem").string(), (base / role / "cert.pem").string(),
                       (base / role / "key.pem").string(), (base / "governance.p7s").string(),
                       (base / role / "permissions.p7s").string()};
}

void CheckSecurityFiles(const SecurityFiles& files) {
  ERR_clear_error();
  const Certificate ca = ReadCertificate("CA certificate", files.ca_cert);
  const Certificate cert = ReadCertificate("certificate", files.cert);

  const Store store(X509_STORE_new());
  if (store == nullptr || X509_STORE_add_cert(store.get(), ca.get()) != 1) {
    Refuse("CA certificate", files.ca_cert, "cannot be used as a trust store: " + OpenSslErrors());
  }
  const StoreContext context(X509_STORE_CTX_new());
  if (context == nullptr ||
      X509_STORE_CTX_init(context.get(), store.get(), cert.get(), nullptr) != 1) {
    Refuse("certificate", files.cert, "cannot be verified: " + OpenSslErrors());
  }
  if (X509_verify_cert(context.get()) != 1) {
    Refuse("certificate", files.cert,
           "not issued by the CA " + files.ca_cert + ": " +
               X509_verify_cert_error_string(X509_STORE_CTX_get_error(context.get())));
  }

  {
    const Bio in = OpenFile("private key", files.key);
    // No passphrase: an encrypted key fails here instead of prompting on the terminal.
    pem_password_cb* const no_passphrase = [](char*, int, int, void*) { return 0; };
    const PrivateKey key(PEM_read_bio_PrivateKey(in.get(), nullptr, no_passphrase, nullptr));
    if (key == nullptr) {
      Refuse("private key", files.key, "not an unencrypted PEM private key: " + OpenSslErrors());
    }
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      ERR_clear_error();
      Refuse("private key", files.key, "not the key of the certificate " + files.cert);
    }
  }

  VerifiedContent("governance", files.governance, store.get(), files.ca_cert);
  const std::string permissions =
      VerifiedContent("permissions", files.permissions, store.get(), files.ca_cert);
  const std::string subject = SubjectOf(cert.get());
  const std::vector<std::string> granted = GrantedSubjects(permissions);
  const bool match = std::any_of(granted.begin(), granted.end(), [&](const std::string& s) {
    return NameParts(s) == NameParts(subject);
  });
  if (!match) {
    std::string listed;
    for (const std::string& s : granted) listed += (listed.empty() ? "'" : ", '") + s + "'";
    Refuse("permissions", files.permissions,
           "no grant for the subject '" + subject + "' of the certificate " + files.cert +
               " (granted: " + (listed.empty() ? "none" : listed) + ")");
  }
}

}  // namespace adcs::dds
