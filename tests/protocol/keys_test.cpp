// The keys of the trust model (issue #33, protocol/keys.hpp) against published test vectors
// where there are some (Ed25519: RFC 8032 section 7.1, test 1) and against their own laws where
// not: both ends of a key agreement reach the same keys, a MAC fails on any change of key or
// message, a fingerprint names one key.
#include "protocol/keys.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cstring>

namespace kenka::net {
namespace {

Bytes hex(const std::string& h) {
  Bytes b(h.size() / 2);
  EXPECT_TRUE(from_hex(h, b.data(), b.size()));
  return b;
}

TEST(Keys, Ed25519MatchesRfc8032TestOne) {
  // RFC 8032, 7.1, TEST 1: the secret key (seed), its public key, and the signature of the
  // empty message.
  const Bytes seed = hex("9d61b19deffd5a60ba844af492ec2cc44449c5697b326919703bac031cae7f60");
  const Bytes pub = hex("d75a980182b10ab7d54bfed3c964073a0ee172f3daa62325af021a68f707511a");
  const Bytes sig = hex(
      "e5564300c360ac729086e2cc806e828a84877f1eb8e5d974d873e065224901555fb8821590a33bacc61e39701cf9b46bd25bf5f0595bbe24"
      "655141438e7a100b");
  std::uint8_t secret[64];
  std::copy(seed.begin(), seed.end(), secret);
  std::copy(pub.begin(), pub.end(), secret + 32);
  SigningKey k;
  ASSERT_TRUE(SigningKey::from_secret(secret, k));
  EXPECT_EQ(Bytes(k.public_key.begin(), k.public_key.end()), pub);
  const Signature s = sign(k, Bytes{});
  EXPECT_EQ(Bytes(s.begin(), s.end()), sig);
  EXPECT_TRUE(verify(k.public_key, Bytes{}, s.data()));
  EXPECT_FALSE(verify(k.public_key, Bytes{0}, s.data()));
  // A secret whose public half is not its seed's is refused.
  secret[40] ^= 1;
  EXPECT_FALSE(SigningKey::from_secret(secret, k));
}

TEST(Keys, BothEndsOfAKeyAgreementReachTheSameKeys) {
  const KxKey client = KxKey::generate(), host = KxKey::generate();
  const Session c = client_session(client, host.public_key);
  const Session h = host_session(host, client.public_key);
  ASSERT_TRUE(c.valid && h.valid);
  EXPECT_EQ(c.tx, h.rx);
  EXPECT_EQ(c.rx, h.tx);
  EXPECT_NE(c.tx, c.rx);
  // Another client agrees other keys with the same host.
  const Session other = client_session(KxKey::generate(), host.public_key);
  EXPECT_NE(other.tx, c.tx);
  // A low-order point (all zeros) gives no session (libsodium refuses it).
  PublicKey zero{};
  EXPECT_FALSE(client_session(client, zero).valid);
  EXPECT_FALSE(host_session(host, zero).valid);
}

TEST(Keys, AMacFailsOnAnyChangeOfKeyOrMessage) {
  SessionKey k;
  k.fill(7);
  Bytes msg{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  const Mac m = mac(k, msg);
  EXPECT_EQ(m, mac(k, msg));  // a function of its inputs
  EXPECT_TRUE(verify_mac(k, msg, m.data()));
  EXPECT_TRUE(verify_mac(k, msg, m.data(), 8));  // the host's streams send its first 8 bytes
  for (std::size_t i = 0; i < msg.size(); ++i) {
    Bytes changed = msg;
    changed[i] ^= 0x01;
    EXPECT_FALSE(verify_mac(k, changed, m.data())) << "byte " << i;
    EXPECT_FALSE(verify_mac(k, changed, m.data(), 8)) << "byte " << i;
  }
  Bytes longer = msg;
  longer.push_back(0);
  EXPECT_FALSE(verify_mac(k, longer, m.data()));
  SessionKey other = k;
  other[31] ^= 0x80;
  EXPECT_FALSE(verify_mac(other, msg, m.data()));
  Mac flipped = m;
  flipped[15] ^= 1;
  EXPECT_FALSE(verify_mac(k, msg, flipped.data()));
  EXPECT_FALSE(verify_mac(k, msg, m.data(), 0));
}

TEST(Keys, AFingerprintNamesOneKey) {
  const SigningKey a = SigningKey::generate(), b = SigningKey::generate();
  const std::string fa = fingerprint(a.public_key);
  ASSERT_EQ(fa.size(), 39u);  // eight groups of four digits
  EXPECT_EQ(fa[4], ' ');
  EXPECT_TRUE(fingerprint_matches(fa, a.public_key));
  EXPECT_FALSE(fingerprint_matches(fa, b.public_key));
  std::string loud = fa;
  for (char& c : loud) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  for (char& c : loud)
    if (c == ' ') c = ':';
  EXPECT_TRUE(fingerprint_matches(loud, a.public_key));
  EXPECT_FALSE(fingerprint_matches(fa.substr(0, 20), a.public_key));  // a prefix is not enough
  EXPECT_FALSE(is_fingerprint("not a key"));
  EXPECT_FALSE(is_fingerprint(fa + "0"));
  EXPECT_TRUE(is_fingerprint(fa));
}

TEST(Keys, HexRoundTripsAndRefusesWhatIsNotHex) {
  const std::uint8_t bytes[] = {0x00, 0x7f, 0x80, 0xff};
  EXPECT_EQ(to_hex(bytes, 4), "007f80ff");
  std::uint8_t back[4];
  EXPECT_TRUE(from_hex("007F80ff", back, 4));
  EXPECT_EQ(std::memcmp(back, bytes, 4), 0);
  EXPECT_FALSE(from_hex("007f80f", back, 4));
  EXPECT_FALSE(from_hex("007f80fg", back, 4));
}

}  // namespace
}  // namespace kenka::net
