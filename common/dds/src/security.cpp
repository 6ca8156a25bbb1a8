#include "ilm/dds/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <tinyxml2.h>

#include <cctype>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace ilm::dds {
namespace {

namespace fs = std::filesystem;

// OpenSSL objects owned by unique_ptr, so that every early throw frees them.
template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
void free_bio(BIO* bio) {
  BIO_free(bio);
}
using BioPtr = std::unique_ptr<BIO, Deleter<BIO, free_bio>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw std::runtime_error("DDS-Security file " + path + ": " + reason);
}

/// The oldest queued OpenSSL error as text (and an empty queue afterwards), for the messages.
std::string openssl_error() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "no OpenSSL detail";
  char text[256];
  ERR_error_string_n(code, text, sizeof text);
  return text;
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, "does not exist");
  if (fs::is_directory(path, ec)) fail(path, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  if (!in || !(text << in.rdbuf())) fail(path, "cannot be read (permissions?)");
  return text.str();
}

BioPtr memory_bio(const std::string& text) {
  return BioPtr(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

std::string bio_text(BIO* bio) {
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio, &data);
  return std::string(data, static_cast<size_t>(size));
}

std::string time_text(const ASN1_TIME* time) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(bio.get(), time);
  return bio_text(bio.get());
}

X509Ptr load_certificate(const std::string& path) {
  const std::string text = read_file(path);
  X509Ptr cert(PEM_read_bio_X509(memory_bio(text).get(), nullptr, nullptr, nullptr));
  if (!cert) fail(path, "not a PEM certificate (" + openssl_error() + ")");
  return cert;
}

/// Certificates are checked against this machine's clock, as Fast DDS does.
void check_certificate_validity(X509* cert, const std::string& path) {
  if (X509_cmp_current_time(X509_get0_notBefore(cert)) > 0)
    fail(path, "certificate not yet valid (not before " + time_text(X509_get0_notBefore(cert)) +
                   "; is this machine's clock right?)");
  if (X509_cmp_current_time(X509_get0_notAfter(cert)) < 0)
    fail(path, "certificate expired on " + time_text(X509_get0_notAfter(cert)) +
                   " (rerun deploy/security/make-certs.sh)");
}

StorePtr trust_store(X509* ca) {
  StorePtr store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca) != 1)
    throw std::runtime_error("cannot build an OpenSSL trust store: " + openssl_error());
  return store;
}

void check_issued_by(X509* cert, const std::string& path, X509* ca, const std::string& ca_path) {
  StorePtr store = trust_store(ca);
  StoreCtxPtr ctx(X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr) != 1)
    throw std::runtime_error("cannot start an OpenSSL certificate check: " + openssl_error());
  if (X509_verify_cert(ctx.get()) != 1)
    fail(path, "certificate not signed by the identity CA " + ca_path + " (" +
                   X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")");
}

void check_key_matches(const std::string& key_path, X509* cert, const std::string& cert_path) {
  const std::string text = read_file(key_path);
  KeyPtr key(PEM_read_bio_PrivateKey(memory_bio(text).get(), nullptr, nullptr, nullptr));
  if (!key) fail(key_path, "not an unencrypted PEM private key (" + openssl_error() + ")");
  if (X509_check_private_key(cert, key.get()) != 1) {
    ERR_clear_error();
    fail(key_path, "private key does not match the certificate " + cert_path);
  }
}

bool looks_like_xml(const std::string& text) {
  for (const char c : text) {
    if (!std::isspace(static_cast<unsigned char>(c))) return c == '<';
  }
  return false;
}

/// The content of an S/MIME document signed by `ca`, read the way Fast DDS reads governance and
/// permissions (SMIME_read_PKCS7, then PKCS7_verify with PKCS7_TEXT against the CA alone).
std::string signed_content(const std::string& path, X509* ca, const std::string& ca_path) {
  const std::string text = read_file(path);
  BIO* detached = nullptr;  // the signed text of a multipart/signed message
  Pkcs7Ptr p7(SMIME_read_PKCS7(memory_bio(text).get(), &detached));
  BioPtr content(detached);
  if (!p7) {
    ERR_clear_error();
    if (looks_like_xml(text))
      fail(path,
           "unsigned: plain XML, not S/MIME (sign it with openssl smime -sign -text -signer "
           "<permissions CA>, see deploy/security/make-certs.sh)");
    fail(path, "not an S/MIME signed document (-outform PEM is not accepted either)");
  }
  StorePtr store = trust_store(ca);
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1)
    fail(path,
         "signature does not verify against the permissions CA " + ca_path + " (" + openssl_error() + ")");
  return bio_text(out.get());
}

std::string rfc2253_subject(X509* cert) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(bio.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  return bio_text(bio.get());
}

// --- the governance and permissions XML, through tinyxml2 -----------------------------------------

/// The signed document parsed; fails naming `path` when it is not well-formed XML.
std::unique_ptr<tinyxml2::XMLDocument> parse_xml(const std::string& text, const std::string& path) {
  auto doc = std::make_unique<tinyxml2::XMLDocument>();
  if (doc->Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
    fail(path, std::string("signed content is not well-formed XML (") + doc->ErrorStr() + ")");
  return doc;
}

/// Every element named `name` below `parent`, at any depth, in document order.
void collect_elements(const tinyxml2::XMLNode& parent, const char* name,
                      std::vector<const tinyxml2::XMLElement*>& found) {
  for (const tinyxml2::XMLElement* e = parent.FirstChildElement(); e; e = e->NextSiblingElement()) {
    if (std::strcmp(e->Name(), name) == 0) found.push_back(e);
    collect_elements(*e, name, found);
  }
}

std::vector<const tinyxml2::XMLElement*> elements(const tinyxml2::XMLNode& parent, const char* name) {
  std::vector<const tinyxml2::XMLElement*> found;
  collect_elements(parent, name, found);
  return found;
}

/// The text of the first element `name` below `parent`, without surrounding white space.
std::optional<std::string> first_text(const tinyxml2::XMLNode& parent, const char* name) {
  const std::vector<const tinyxml2::XMLElement*> found = elements(parent, name);
  if (found.empty()) return std::nullopt;
  const std::string text = found.front()->GetText() ? found.front()->GetText() : "";
  const size_t begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return std::string();
  return text.substr(begin, text.find_last_not_of(" \t\r\n") - begin + 1);
}

/// A permissions time as Fast DDS 2.9 reads it: "%Y-%m-%dT%T" through std::mktime, i.e. in this
/// machine's local time zone (make-certs.sh writes UTC; the robots run in UTC).
std::time_t permissions_time(const std::string& text, const std::string& path, const std::string& what) {
  std::tm time{};
  std::istringstream in(text);
  in >> std::get_time(&time, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) fail(path, what + " '" + text + "' is not YYYY-MM-DDTHH:MM:SS");
  time.tm_isdst = -1;
  return std::mktime(&time);
}

void check_grant_validity(const tinyxml2::XMLElement& grant, const std::string& path,
                          const std::string& subject) {
  const std::optional<std::string> begin = first_text(grant, "not_before");
  const std::optional<std::string> end = first_text(grant, "not_after");
  if (!begin || !end) fail(path, "grant for " + subject + " has no <validity><not_before>/<not_after>");
  const std::time_t now = std::time(nullptr);
  if (now < permissions_time(*begin, path, "not_before"))
    fail(path, "permissions for " + subject + " not yet valid (not_before " + *begin +
                   "; is this machine's clock right?)");
  if (now > permissions_time(*end, path, "not_after"))
    fail(path, "permissions for " + subject + " expired (not_after " + *end +
                   "; rerun deploy/security/make-certs.sh)");
}

/// The grant whose subject_name is exactly the certificate's RFC 2253 subject must be in force.
/// Fast DDS needs the RFC 2253 order (CN first); "C=..., O=..., CN=..." or "/O=.../CN=..." fail.
void check_permissions(const std::string& xml, const std::string& path, X509* cert,
                       const std::string& cert_path) {
  const std::unique_ptr<tinyxml2::XMLDocument> doc = parse_xml(xml, path);
  if (elements(*doc, "permissions").empty())
    fail(path, "no <permissions> element (is this a governance file?)");
  const std::string subject = rfc2253_subject(cert);
  std::string seen;
  for (const tinyxml2::XMLElement* grant : elements(*doc, "grant")) {
    const std::string name = first_text(*grant, "subject_name").value_or("");
    if (name == subject) return check_grant_validity(*grant, path, subject);
    seen += (seen.empty() ? "\"" : ", \"") + name + "\"";
  }
  fail(path, "no grant with subject_name \"" + subject + "\" (the RFC 2253 subject of " + cert_path +
                 "); grants found: " + (seen.empty() ? "none" : seen));
}

void set_property(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& name,
                  const std::string& value) {
  auto& properties = qos.properties().properties();
  for (auto& property : properties) {
    if (property.name() == name) {
      property.value() = value;
      return;
    }
  }
  properties.emplace_back(name, value);
}

std::string file_uri(const std::string& path) {
  return "file://" + fs::absolute(path).lexically_normal().string();
}

}  // namespace

SecurityFiles security_files_for(const std::string& dir, const std::string& member, bool all_topics) {
  const fs::path base(dir);
  SecurityFiles files;
  files.identity_ca = (base / "ca_cert.pem").string();
  files.permissions_ca = files.identity_ca;  // make-certs.sh: one team CA for both roles
  files.identity_certificate = (base / (member + "_cert.pem")).string();
  files.private_key = (base / (member + "_key.pem")).string();
  files.governance = (base / (all_topics ? "governance_all.smime" : "governance_team.smime")).string();
  files.permissions = (base / ("permissions_" + member + (all_topics ? ".all.smime" : ".smime"))).string();
  return files;
}

void check_security_files(const SecurityFiles& files) {
  X509Ptr identity_ca = load_certificate(files.identity_ca);
  check_certificate_validity(identity_ca.get(), files.identity_ca);
  X509Ptr permissions_ca = load_certificate(files.permissions_ca);
  check_certificate_validity(permissions_ca.get(), files.permissions_ca);

  X509Ptr cert = load_certificate(files.identity_certificate);
  check_certificate_validity(cert.get(), files.identity_certificate);
  check_issued_by(cert.get(), files.identity_certificate, identity_ca.get(), files.identity_ca);
  check_key_matches(files.private_key, cert.get(), files.identity_certificate);

  const std::unique_ptr<tinyxml2::XMLDocument> governance = parse_xml(
      signed_content(files.governance, permissions_ca.get(), files.permissions_ca), files.governance);
  if (elements(*governance, "domain_access_rules").empty())
    fail(files.governance, "no <domain_access_rules> element (is this a permissions file?)");
  const std::string permissions =
      signed_content(files.permissions, permissions_ca.get(), files.permissions_ca);
  check_permissions(permissions, files.permissions, cert.get(), files.identity_certificate);
}

void apply_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityFiles& files) {
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  set_property(qos, "dds.sec.auth.plugin", "builtin.PKI-DH");
  set_property(qos, auth + "identity_ca", file_uri(files.identity_ca));
  set_property(qos, auth + "identity_certificate", file_uri(files.identity_certificate));
  set_property(qos, auth + "private_key", file_uri(files.private_key));
  set_property(qos, "dds.sec.access.plugin", "builtin.Access-Permissions");
  set_property(qos, access + "permissions_ca", file_uri(files.permissions_ca));
  set_property(qos, access + "governance", file_uri(files.governance));
  set_property(qos, access + "permissions", file_uri(files.permissions));
  set_property(qos, "dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace ilm::dds
