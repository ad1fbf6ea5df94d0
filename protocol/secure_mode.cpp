#include "protocol/secure_mode.hpp"

#include <fstream>
#include <sstream>

#include "protocol/dds_util.hpp"

namespace kenka::net {

namespace {

std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) throw NetError(path + " is missing (make the folder with kenka certs issue)");
  return line;
}

}  // namespace

SecureIdentity load_secure_identity(const std::string& dir) {
  SecureIdentity id;
  id.dir = dir;
  for (const char* f :
       {"identity_ca.pem", "cert.pem", "key.pem", "permissions_ca.pem", "governance.p7s", "permissions.p7s"}) {
    std::ifstream in(dir + "/" + f);
    if (!in) throw NetError(dir + "/" + f + " is missing: --secure wants a folder that kenka certs issue made");
  }
  id.name = first_line(dir + "/name");
  id.role = first_line(dir + "/role");
  if (id.name.empty()) throw NetError(dir + "/name is empty");
  return id;
}

void set_security(dds_qos_t* q, const SecureIdentity& id) {
  // The plugins Debian ships with libddsc0debian, found by CMake (KENKA_DDS_SECURITY_DIR).
  const std::string lib = KENKA_DDS_SECURITY_DIR;
  const auto file = [&](const char* f) { return "file:" + id.dir + "/" + f; };
  dds_qset_prop(q, "dds.sec.auth.library.path", (lib + "/libdds_security_auth.so").c_str());
  dds_qset_prop(q, "dds.sec.auth.library.init", "init_authentication");
  dds_qset_prop(q, "dds.sec.auth.library.finalize", "finalize_authentication");
  dds_qset_prop(q, "dds.sec.crypto.library.path", (lib + "/libdds_security_crypto.so").c_str());
  dds_qset_prop(q, "dds.sec.crypto.library.init", "init_crypto");
  dds_qset_prop(q, "dds.sec.crypto.library.finalize", "finalize_crypto");
  dds_qset_prop(q, "dds.sec.access.library.path", (lib + "/libdds_security_ac.so").c_str());
  dds_qset_prop(q, "dds.sec.access.library.init", "init_access_control");
  dds_qset_prop(q, "dds.sec.access.library.finalize", "finalize_access_control");
  dds_qset_prop(q, "dds.sec.auth.identity_ca", file("identity_ca.pem").c_str());
  dds_qset_prop(q, "dds.sec.auth.identity_certificate", file("cert.pem").c_str());
  dds_qset_prop(q, "dds.sec.auth.private_key", file("key.pem").c_str());
  dds_qset_prop(q, "dds.sec.access.permissions_ca", file("permissions_ca.pem").c_str());
  dds_qset_prop(q, "dds.sec.access.governance", file("governance.p7s").c_str());
  dds_qset_prop(q, "dds.sec.access.permissions", file("permissions.p7s").c_str());
}

std::string from_partition(const std::string& match_id, const std::string& name) {
  return "kenka." + match_id + ".from." + name;
}

std::string from_partitions(const std::string& match_id) {
  return "kenka." + match_id + ".from.*";
}

std::string name_of_from_partition(const std::string& match_id, const std::string& partition) {
  const std::string head = "kenka." + match_id + ".from.";
  if (partition.size() <= head.size() || partition.compare(0, head.size(), head) != 0) return std::string();
  return partition.substr(head.size());
}

}  // namespace kenka::net
