#include "cort/dds/security_profile.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

namespace cort::dds {

namespace fs = std::filesystem;

namespace {

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreContext = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

// OpenSSL's reason for the last failure (and the error queue cleared for the next check).
std::string opensslReason() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "not in the expected format";
  char text[256];
  ERR_error_string_n(code, text, sizeof text);
  return text;
}

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw std::runtime_error("security profile: " + file.string() + ": " + what);
}

Bio openFile(const fs::path& file) {
  if (!std::ifstream(file)) fail(file, fs::exists(file) ? "cannot read it" : "no such file");
  Bio bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) fail(file, "cannot open it: " + opensslReason());
  return bio;
}

Cert readCertificate(const fs::path& file) {
  Bio bio = openFile(file);
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) fail(file, "not a PEM certificate (" + opensslReason() + ")");
  return cert;
}

Store storeOf(const fs::path& ca_file) {
  Cert ca = readCertificate(ca_file);
  Store store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca.get()) != 1) fail(ca_file, "cannot use it as a CA: " + opensslReason());
  return store;
}

// The subject as Fast DDS matches it against a permissions grant's subject_name (PKIDH.cpp).
std::string subjectOf(const Cert& cert) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert.get()), 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  char* data = nullptr;
  const long size = BIO_get_mem_data(out.get(), &data);
  return size > 0 ? std::string(data, static_cast<std::size_t>(size)) : std::string();
}

// Returns the certificate's subject.
std::string checkIdentity(const fs::path& ca_file, const fs::path& cert_file, const fs::path& key_file) {
  Store store = storeOf(ca_file);
  Cert cert = readCertificate(cert_file);
  StoreContext context(X509_STORE_CTX_new());
  if (!context || X509_STORE_CTX_init(context.get(), store.get(), cert.get(), nullptr) != 1)
    fail(cert_file, "cannot verify it: " + opensslReason());
  if (X509_verify_cert(context.get()) != 1)
    fail(cert_file, std::string("not an identity of ") + ca_file.string() + ": " +
                        X509_verify_cert_error_string(X509_STORE_CTX_get_error(context.get())));
  Bio key_bio = openFile(key_file);
  Key key(PEM_read_bio_PrivateKey(key_bio.get(), nullptr, nullptr, nullptr));
  if (!key) fail(key_file, "not an unencrypted PEM private key (" + opensslReason() + ")");
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    fail(key_file, "not the private key of " + cert_file.string());
  }
  return subjectOf(cert);
}

// Verified as Fast DDS's Access-Permissions plugin does (Permissions.cpp: SMIME_read_PKCS7,
// PKCS7_verify with PKCS7_TEXT against the permissions CA).
void checkSigned(const Store& store, const fs::path& ca_file, const fs::path& file) {
  Bio in = openFile(file);
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  if (!p7) fail(file, "not an S/MIME signed document (" + opensslReason() + ")");
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1)
    fail(file, "its signature does not verify with " + ca_file.string() + " (" + opensslReason() + ")");
}

std::string fileUri(const fs::path& file) { return "file://" + file.string(); }  // file:///abs/path

void setProperty(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& name, const std::string& value) {
  auto& properties = qos.properties().properties();
  for (auto& property : properties)
    if (property.name() == name) {
      property.value() = value;
      return;
    }
  properties.emplace_back(name, value);
}

}  // namespace

std::string resolveSecurityDir(const std::string& requested) {
  if (!requested.empty()) return requested;
  const char* env = std::getenv("CORT_SECURITY");
  return env != nullptr ? env : "";
}

std::string applySecurityProfile(const std::string& dir, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  std::error_code ec;
  const fs::path root = fs::absolute(dir, ec).lexically_normal();
  if (ec || !fs::is_directory(root)) fail(dir, "not a security profile directory (deploy/security/make-security.sh makes them)");
  const fs::path identity_ca = root / "identity_ca.pem", cert = root / "cert.pem", key = root / "key.pem",
                 permissions_ca = root / "permissions_ca.pem", governance = root / "governance.p7s",
                 permissions = root / "permissions.p7s";
  const std::string subject = checkIdentity(identity_ca, cert, key);
  const Store permissions_store = storeOf(permissions_ca);
  checkSigned(permissions_store, permissions_ca, governance);
  checkSigned(permissions_store, permissions_ca, permissions);

  setProperty(qos, "dds.sec.auth.plugin", "builtin.PKI-DH");
  setProperty(qos, "dds.sec.auth.builtin.PKI-DH.identity_ca", fileUri(identity_ca));
  setProperty(qos, "dds.sec.auth.builtin.PKI-DH.identity_certificate", fileUri(cert));
  setProperty(qos, "dds.sec.auth.builtin.PKI-DH.private_key", fileUri(key));
  setProperty(qos, "dds.sec.access.plugin", "builtin.Access-Permissions");
  setProperty(qos, "dds.sec.access.builtin.Access-Permissions.permissions_ca", fileUri(permissions_ca));
  setProperty(qos, "dds.sec.access.builtin.Access-Permissions.governance", fileUri(governance));
  setProperty(qos, "dds.sec.access.builtin.Access-Permissions.permissions", fileUri(permissions));
  setProperty(qos, "dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  return subject;
}

}  // namespace cort::dds
