#include "protocol/keys.hpp"

#include <sodium.h>

#include <cctype>
#include <stdexcept>

namespace kenka::net {

namespace {

// libsodium's own init is idempotent and thread-safe; a failure (no entropy source) is fatal
// to every key here.
void ready() {
  static const int rc = sodium_init();
  if (rc < 0) throw std::runtime_error("libsodium could not start (no source of randomness?)");
}

std::string digits_of(std::string_view given) {
  std::string d;
  for (char c : given) {
    if (c == ' ' || c == ':') continue;
    d.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return d;
}

}  // namespace

SigningKey SigningKey::generate() {
  ready();
  SigningKey k;
  crypto_sign_keypair(k.public_key.data(), k.secret.data());
  return k;
}

bool SigningKey::from_secret(const std::uint8_t* secret64, SigningKey& out) {
  ready();
  std::array<std::uint8_t, crypto_sign_SEEDBYTES> seed;
  crypto_sign_ed25519_sk_to_seed(seed.data(), secret64);
  SigningKey k;
  crypto_sign_seed_keypair(k.public_key.data(), k.secret.data(), seed.data());
  sodium_memzero(seed.data(), seed.size());
  if (sodium_memcmp(k.secret.data(), secret64, crypto_sign_SECRETKEYBYTES) != 0) return false;
  out = k;
  return true;
}

SigningKey::~SigningKey() {
  sodium_memzero(secret.data(), secret.size());
}

KxKey KxKey::generate() {
  ready();
  KxKey k;
  crypto_kx_keypair(k.public_key.data(), k.secret.data());
  return k;
}

KxKey::~KxKey() {
  sodium_memzero(secret.data(), secret.size());
}

Session client_session(const KxKey& client, const PublicKey& host_kx) {
  ready();
  Session s;
  s.valid = crypto_kx_client_session_keys(s.rx.data(), s.tx.data(), client.public_key.data(), client.secret.data(),
                                          host_kx.data()) == 0;
  return s;
}

Session host_session(const KxKey& host, const PublicKey& client_kx) {
  ready();
  Session s;
  s.valid = crypto_kx_server_session_keys(s.rx.data(), s.tx.data(), host.public_key.data(), host.secret.data(),
                                          client_kx.data()) == 0;
  return s;
}

Signature sign(const SigningKey& key, const Bytes& message) {
  ready();
  Signature sig;
  crypto_sign_detached(sig.data(), nullptr, message.data(), message.size(), key.secret.data());
  return sig;
}

bool verify(const PublicKey& key, const Bytes& message, const std::uint8_t* signature64) {
  ready();
  return crypto_sign_verify_detached(signature64, message.data(), message.size(), key.data()) == 0;
}

Mac mac(const SessionKey& key, const Bytes& message) {
  ready();
  Mac m;
  crypto_generichash(m.data(), m.size(), message.data(), message.size(), key.data(), key.size());
  return m;
}

bool verify_mac(const SessionKey& key, const Bytes& message, const std::uint8_t* sent, std::size_t n) {
  if (n == 0 || n > 16) return false;
  const Mac m = mac(key, message);
  return sodium_memcmp(m.data(), sent, n) == 0;  // constant time: no timing oracle on the MAC
}

void random_bytes(std::uint8_t* out, std::size_t n) {
  ready();
  randombytes_buf(out, n);
}

std::uint64_t random_u64() {
  std::uint64_t v = 0;
  random_bytes(reinterpret_cast<std::uint8_t*>(&v), sizeof v);
  return v;
}

std::string fingerprint(const PublicKey& key) {
  ready();
  std::array<std::uint8_t, 16> h;
  crypto_generichash(h.data(), h.size(), key.data(), key.size(), nullptr, 0);
  const std::string d = to_hex(h.data(), h.size());
  std::string out;
  for (std::size_t i = 0; i < d.size(); i += 4) out += (i ? " " : "") + d.substr(i, 4);
  return out;
}

bool is_fingerprint(std::string_view given) {
  const std::string d = digits_of(given);
  if (d.size() != 32) return false;
  for (char c : d)
    if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

bool fingerprint_matches(std::string_view given, const PublicKey& key) {
  return is_fingerprint(given) && digits_of(given) == digits_of(fingerprint(key));
}

std::string to_hex(const std::uint8_t* bytes, std::size_t n) {
  static const char* kDigits = "0123456789abcdef";
  std::string s(2 * n, '0');
  for (std::size_t i = 0; i < n; ++i) {
    s[2 * i] = kDigits[bytes[i] >> 4];
    s[2 * i + 1] = kDigits[bytes[i] & 15];
  }
  return s;
}

bool from_hex(std::string_view text, std::uint8_t* out, std::size_t n) {
  if (text.size() != 2 * n) return false;
  const auto nibble = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const int hi = nibble(text[2 * i]), lo = nibble(text[2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    out[i] = static_cast<std::uint8_t>(hi << 4 | lo);
  }
  return true;
}

}  // namespace kenka::net
