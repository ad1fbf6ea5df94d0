#include "cli/match_authority.hpp"

#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "cli/atomic_file.hpp"

namespace kenka::cli {

namespace {

template <typename T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const { F(p); }
};
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using P7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

std::string ssl_error(const std::string& what) {
  const unsigned long e = ERR_get_error();
  char buf[256] = "unknown error";
  if (e) ERR_error_string_n(e, buf, sizeof buf);
  ERR_clear_error();
  return what + " (OpenSSL: " + buf + ")";
}

void ok(int rc, const std::string& what) {
  if (rc <= 0) throw std::runtime_error(ssl_error(what));
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read (" + std::strerror(errno) + ")");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

void make_dir(const std::string& path) {
  if (::mkdir(path.c_str(), 0700) != 0 && errno != EEXIST)
    throw std::runtime_error(path + ": cannot make the folder (" + std::strerror(errno) + ")");
}

// EC P-256: what the DDS Security specification's built-in authentication names
// (ECDSA-SHA256 with prime256v1, DDS Security 1.1, 9.3.1), beside RSA-2048.
Key new_key() {
  Key k(EVP_PKEY_Q_keygen(nullptr, nullptr, "EC", "P-256"));
  if (!k) throw std::runtime_error(ssl_error("making a key"));
  return k;
}

std::string pem_of(const Key& k) {
  Bio b(BIO_new(BIO_s_mem()));
  ok(PEM_write_bio_PrivateKey(b.get(), k.get(), nullptr, nullptr, 0, nullptr, nullptr), "writing a key");
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string pem_of(const Cert& c) {
  Bio b(BIO_new(BIO_s_mem()));
  ok(PEM_write_bio_X509(b.get(), c.get()), "writing a certificate");
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

Key read_key(const std::string& path) {
  const std::string pem = read_file(path);
  Bio b(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size())));
  Key k(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
  if (!k) throw std::runtime_error(ssl_error(path + ": not a private key"));
  return k;
}

Cert read_cert(const std::string& path) {
  const std::string pem = read_file(path);
  Bio b(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size())));
  Cert c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) throw std::runtime_error(ssl_error(path + ": not a certificate"));
  return c;
}

void add_name(X509_NAME* n, const std::string& cn) {
  ok(X509_NAME_add_entry_by_txt(n, "O", MBSTRING_UTF8, reinterpret_cast<const unsigned char*>("kenka"), -1, -1, 0),
     "naming a certificate");
  ok(X509_NAME_add_entry_by_txt(n, "CN", MBSTRING_UTF8, reinterpret_cast<const unsigned char*>(cn.c_str()), -1, -1, 0),
     "naming a certificate");
}

void add_ext(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (!ext) throw std::runtime_error(ssl_error(std::string("a certificate's extension ") + value));
  const int rc = X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
  ok(rc, "adding a certificate's extension");
}

// A certificate for `key` named `cn`, signed by `issuer_key` (itself where `issuer` is null).
Cert make_cert(const Key& key, const std::string& cn, X509* issuer, const Key& issuer_key, std::time_t not_before,
               std::time_t not_after, bool ca) {
  Cert c(X509_new());
  ok(X509_set_version(c.get(), 2), "a certificate's version");
  unsigned char serial[16];
  ok(RAND_bytes(serial, sizeof serial), "a certificate's serial");
  serial[0] &= 0x7f;  // positive
  BIGNUM* bn = BN_bin2bn(serial, sizeof serial, nullptr);
  ok(bn && BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(c.get())) ? 1 : 0, "a certificate's serial");
  BN_free(bn);
  ok(ASN1_TIME_set(X509_getm_notBefore(c.get()), not_before) ? 1 : 0, "a certificate's start");
  ok(ASN1_TIME_set(X509_getm_notAfter(c.get()), not_after) ? 1 : 0, "a certificate's end");
  ok(X509_set_pubkey(c.get(), key.get()), "a certificate's key");
  add_name(X509_get_subject_name(c.get()), cn);
  ok(X509_set_issuer_name(c.get(), issuer ? X509_get_subject_name(issuer) : X509_get_subject_name(c.get())),
     "a certificate's issuer");
  X509* by = issuer ? issuer : c.get();
  add_ext(c.get(), by, NID_basic_constraints, ca ? "critical,CA:TRUE" : "critical,CA:FALSE");
  add_ext(c.get(), by, NID_key_usage,
          ca ? "critical,keyCertSign,cRLSign,digitalSignature" : "critical,digitalSignature");
  add_ext(c.get(), by, NID_subject_key_identifier, "hash");
  if (issuer) add_ext(c.get(), by, NID_authority_key_identifier, "keyid:always");
  ok(X509_sign(c.get(), issuer_key.get(), EVP_sha256()), "signing a certificate");
  return c;
}

// An S/MIME signed document (multipart/signed, its text clear), as `openssl smime -sign -text`
// makes it and Cyclone's access control reads it (DDS Security 1.1, 9.4.1.2.3).
std::string smime_sign(const std::string& text, const Cert& ca, const Key& ca_key) {
  Bio in(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  P7 p7(PKCS7_sign(ca.get(), ca_key.get(), nullptr, in.get(), PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM));
  if (!p7) throw std::runtime_error(ssl_error("signing a document"));
  Bio out(BIO_new(BIO_s_mem()));
  Bio again(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  ok(SMIME_write_PKCS7(out.get(), p7.get(), again.get(), PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM),
     "writing a signed document");
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string iso(std::time_t t) {
  char buf[32];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

// Every kenka topic on every domain kenka uses: authenticated participants only, the
// discovery, liveliness and data of every topic encrypted, reading and writing by permission.
std::string governance_xml() {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>kenka_*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

std::string topics_xml(std::initializer_list<const char*> topics) {
  std::string s = "<topics>";
  for (const char* t : topics) s += std::string("<topic>") + t + "</topic>";
  return s + "</topics>";
}

// What each role may do. A host writes what only the host may (the announcement, the join
// replies, snapshots, events, haptic feeds, the kites' pictures) and reads the rest; a player
// writes its join requests, inputs and kite offers, and only in the partition named after itself (the host binds the
// slot to that name), and reads what the host writes; a spectator writes its join request and reads.
std::string permissions_xml(const std::string& name, Role role, std::time_t not_before, std::time_t not_after) {
  const std::string host_topics = topics_xml({"kenka_announcement", "kenka_join_reply", "kenka_snapshot", "kenka_event",
                                              "kenka_haptic", "kenka_kite_texture"});
  const std::string client_topics = topics_xml({"kenka_join_request", "kenka_input", "kenka_kite_offer"});
  const std::string every = "<partitions><partition>*</partition></partitions>";
  const std::string own = "<partitions><partition>kenka.*.from." + name + "</partition></partitions>";
  std::string rule;
  switch (role) {
    case Role::Host:
      rule = "<publish>" + host_topics + every + "</publish><subscribe>" + client_topics + every +
             "</subscribe><subscribe>" + topics_xml({"kenka_announcement"}) + every + "</subscribe>";
      break;
    case Role::Player:
      rule = "<publish>" + client_topics + own + "</publish><subscribe>" + host_topics + every + "</subscribe>";
      break;
    case Role::Spectator:
      rule = "<publish>" + topics_xml({"kenka_join_request"}) + own + "</publish><subscribe>" + host_topics + every +
             "</subscribe>";
      break;
  }
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name=")" +
         name + R"(">
      <subject_name>)" +
         subject_of(name) + R"(</subject_name>
      <validity><not_before>)" +
         iso(not_before) + "</not_before><not_after>" + iso(not_after) + R"(</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        )" +
         rule + R"(
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
}

void check_name(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] == '.')
    throw std::runtime_error("'" + name + "' is not a participant's name (1 to 64 letters, digits, '.', '_', '-')");
  for (char c : name) {
    const bool good =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
    if (!good)
      throw std::runtime_error("'" + name + "' is not a participant's name (letters, digits, '.', '_' and '-')");
  }
}

}  // namespace

bool parse_role(const std::string& text, Role& out) {
  if (text == "host")
    out = Role::Host;
  else if (text == "player")
    out = Role::Player;
  else if (text == "spectator")
    out = Role::Spectator;
  else
    return false;
  return true;
}

const char* role_name(Role r) {
  switch (r) {
    case Role::Host:
      return "host";
    case Role::Player:
      return "player";
    case Role::Spectator:
      return "spectator";
  }
  return "?";
}

std::string subject_of(const std::string& name) {
  return "CN=" + name + ",O=kenka";
}

void init_authority(const std::string& dir, int days) {
  make_dir(dir);
  const std::string key_path = dir + "/ca.key.pem";
  if (exists(key_path) || exists(dir + "/ca.pem"))
    throw std::runtime_error(dir + " already holds a match authority (ca.key.pem): not overwritten");
  const Key key = new_key();
  const std::time_t now = std::time(nullptr);
  const Cert ca = make_cert(key, "kenka match authority", nullptr, key, now - 60, now + days * 86400L, true);
  write_file_atomically(key_path, pem_of(key), 0600);
  write_file_atomically(dir + "/ca.pem", pem_of(ca));
  write_file_atomically(dir + "/governance.xml", governance_xml());
  write_file_atomically(dir + "/governance.p7s", smime_sign(governance_xml(), ca, key));
}

void issue_identity(const std::string& dir, const std::string& name, Role role, std::time_t not_before,
                    std::time_t not_after) {
  check_name(name);
  if (!(not_after > not_before)) throw std::runtime_error("a certificate must end after it starts");
  const Key ca_key = read_key(dir + "/ca.key.pem");
  const Cert ca = read_cert(dir + "/ca.pem");
  const std::string out = dir + "/" + name;
  if (exists(out + "/key.pem")) throw std::runtime_error(out + " already holds an identity: not overwritten");
  make_dir(out);
  const Key key = new_key();
  const Cert cert = make_cert(key, name, ca.get(), ca_key, not_before, not_after, false);
  const std::string permissions = permissions_xml(name, role, not_before, not_after);
  write_file_atomically(out + "/key.pem", pem_of(key), 0600);
  write_file_atomically(out + "/cert.pem", pem_of(cert));
  write_file_atomically(out + "/identity_ca.pem", pem_of(ca));
  write_file_atomically(out + "/permissions_ca.pem", pem_of(ca));
  write_file_atomically(out + "/governance.p7s", read_file(dir + "/governance.p7s"));
  write_file_atomically(out + "/permissions.xml", permissions);
  write_file_atomically(out + "/permissions.p7s", smime_sign(permissions, ca, ca_key));
  write_file_atomically(out + "/role", std::string(role_name(role)) + "\n");
  write_file_atomically(out + "/name", name + "\n");
}

}  // namespace kenka::cli
