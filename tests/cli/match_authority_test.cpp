// The secure mode's match authority (issue #33, cli/match_authority.hpp), checked with OpenSSL
// as a second method: each participant's certificate verifies against the authority's and not
// against another's, an expired one fails as expired, and the governance and permissions
// documents verify as S/MIME signed by the authority (what Cyclone's access control checks)
// and say what each role may write.
#include "cli/match_authority.hpp"

#include <gtest/gtest.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace kenka::cli {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

X509* cert_at(const std::string& path) {
  const std::string pem = slurp(path);
  BIO* b = BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size()));
  X509* c = PEM_read_bio_X509(b, nullptr, nullptr, nullptr);
  BIO_free(b);
  return c;
}

// X509_V_OK, or why `cert` does not verify against `ca`.
int verify(const std::string& cert, const std::string& ca) {
  X509* c = cert_at(cert);
  X509* root = cert_at(ca);
  X509_STORE* store = X509_STORE_new();
  X509_STORE_add_cert(store, root);
  X509_STORE_CTX* ctx = X509_STORE_CTX_new();
  X509_STORE_CTX_init(ctx, store, c, nullptr);
  const int ok = X509_verify_cert(ctx);
  const int err = ok == 1 ? X509_V_OK : X509_STORE_CTX_get_error(ctx);
  X509_STORE_CTX_free(ctx);
  X509_STORE_free(store);
  X509_free(root);
  X509_free(c);
  return err;
}

// The signed document's text, or empty where its signature does not verify against `ca`.
std::string smime_text(const std::string& p7s, const std::string& ca) {
  const std::string data = slurp(p7s);
  BIO* in = BIO_new_mem_buf(data.data(), static_cast<int>(data.size()));
  BIO* content = nullptr;
  PKCS7* p7 = SMIME_read_PKCS7(in, &content);
  X509* root = cert_at(ca);
  X509_STORE* store = X509_STORE_new();
  X509_STORE_add_cert(store, root);
  BIO* out = BIO_new(BIO_s_mem());
  const int ok = p7 ? PKCS7_verify(p7, nullptr, store, content, out, PKCS7_TEXT) : 0;
  std::string text;
  if (ok == 1) {
    char* p = nullptr;
    const long n = BIO_get_mem_data(out, &p);
    text.assign(p, static_cast<std::size_t>(n));
  }
  BIO_free(out);
  X509_STORE_free(store);
  X509_free(root);
  PKCS7_free(p7);
  BIO_free(content);
  BIO_free(in);
  return text;
}

class MatchAuthority : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/kenka-ca-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }
  std::string dir_;
};

TEST_F(MatchAuthority, ParticipantsCertificatesVerifyAgainstTheirAuthorityOnly) {
  const std::string a = dir_ + "/a", b = dir_ + "/b";
  init_authority(a, 30);
  init_authority(b, 30);
  const std::time_t now = std::time(nullptr);
  issue_identity(a, "alice", Role::Player, now - 60, now + 86400);
  issue_identity(b, "mallory", Role::Player, now - 60, now + 86400);
  EXPECT_EQ(verify(a + "/alice/cert.pem", a + "/ca.pem"), X509_V_OK);
  EXPECT_EQ(verify(a + "/alice/cert.pem", a + "/alice/identity_ca.pem"), X509_V_OK);
  EXPECT_NE(verify(b + "/mallory/cert.pem", a + "/ca.pem"), X509_V_OK);  // another authority's
  X509* c = cert_at(a + "/alice/cert.pem");
  char subject[256];
  X509_NAME_oneline(X509_get_subject_name(c), subject, sizeof subject);
  X509_free(c);
  EXPECT_NE(std::string(subject).find("CN=alice"), std::string::npos) << subject;
  struct stat st {};
  ASSERT_EQ(::stat((a + "/ca.key.pem").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  ASSERT_EQ(::stat((a + "/alice/key.pem").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
}

TEST_F(MatchAuthority, AnExpiredCertificateFailsAsExpired) {
  init_authority(dir_, 30);
  const std::time_t now = std::time(nullptr);
  issue_identity(dir_, "late", Role::Player, now - 2 * 86400, now - 86400);
  EXPECT_EQ(verify(dir_ + "/late/cert.pem", dir_ + "/ca.pem"), X509_V_ERR_CERT_HAS_EXPIRED);
}

TEST_F(MatchAuthority, TheDocumentsAreSignedByTheAuthorityAndSayWhoWritesWhat) {
  init_authority(dir_, 30);
  const std::time_t now = std::time(nullptr);
  issue_identity(dir_, "box", Role::Host, now - 60, now + 86400);
  issue_identity(dir_, "alice", Role::Player, now - 60, now + 86400);
  const std::string governance = smime_text(dir_ + "/governance.p7s", dir_ + "/ca.pem");
  EXPECT_NE(governance.find("<allow_unauthenticated_participants>false"), std::string::npos);
  EXPECT_NE(governance.find("<data_protection_kind>ENCRYPT"), std::string::npos);
  const std::string host = smime_text(dir_ + "/box/permissions.p7s", dir_ + "/ca.pem");
  const std::string player = smime_text(dir_ + "/alice/permissions.p7s", dir_ + "/ca.pem");
  ASSERT_FALSE(host.empty());
  ASSERT_FALSE(player.empty());
  EXPECT_NE(player.find("<subject_name>CN=alice,O=kenka</subject_name>"), std::string::npos);
  // A player writes its requests and inputs only in its own partition, and none of the host's topics.
  const std::string publish =
      player.substr(player.find("<publish>"), player.find("</publish>") - player.find("<publish>"));
  EXPECT_NE(publish.find("kenka_input"), std::string::npos);
  EXPECT_NE(publish.find("<partition>kenka.*.from.alice</partition>"), std::string::npos);
  EXPECT_EQ(publish.find("kenka_snapshot"), std::string::npos);
  EXPECT_EQ(publish.find("kenka_announcement"), std::string::npos);
  const std::string host_publish =
      host.substr(host.find("<publish>"), host.find("</publish>") - host.find("<publish>"));
  EXPECT_NE(host_publish.find("kenka_announcement"), std::string::npos);
  EXPECT_EQ(host_publish.find("kenka_input"), std::string::npos);
  // Signed by another authority: it does not verify.
  const std::string other = dir_ + "/other";
  init_authority(other, 30);
  EXPECT_TRUE(smime_text(dir_ + "/alice/permissions.p7s", other + "/ca.pem").empty());
}

TEST_F(MatchAuthority, NothingIsOverwrittenAndNamesAreChecked) {
  init_authority(dir_, 30);
  EXPECT_THROW(init_authority(dir_, 30), std::runtime_error);
  const std::time_t now = std::time(nullptr);
  issue_identity(dir_, "alice", Role::Player, now, now + 60);
  EXPECT_THROW(issue_identity(dir_, "alice", Role::Player, now, now + 60), std::runtime_error);
  for (const char* bad : {"", "../x", "a b", ".hidden", "a/b"})
    EXPECT_THROW(issue_identity(dir_, bad, Role::Player, now, now + 60), std::runtime_error) << bad;
  EXPECT_THROW(issue_identity(dir_, "bob", Role::Player, now, now), std::runtime_error);
}

}  // namespace
}  // namespace kenka::cli
