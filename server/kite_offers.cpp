#include "server/kite_offers.hpp"

#include <algorithm>
#include <cstring>

#include "kenka/asset_error.hpp"
#include "kenka/design_rules.hpp"
#include "kenka/kite_design.hpp"
#include "kenka/scenario.hpp"
#include "protocol/dds_util.hpp"
#include "protocol/topics.hpp"
#include "protocol/wire_auth.hpp"

namespace kenka::server {

std::string own_kite_problem(const OwnKite& k) {
  if (!is_asset_name(k.name))
    return "the name '" + k.name.substr(0, 32) + "' is not a kite's (letters, digits, '-', '_' and '.')";
  try {
    const KiteDesign d = parse_kite_design(k.design, k.name + ".kite");
    if (std::string why = design_problem(d); !why.empty()) return why;
    if (d.texture.empty() && !k.picture.empty()) return "a picture came with a design that names no texture";
    if (!d.texture.empty() && k.picture.empty())
      return "the design names the texture " + d.texture + ", which did not come with it";
    return k.picture.empty() ? "" : texture_problem(k.picture);
  } catch (const AssetError& e) {
    return e.what();
  }
}

void KiteOffers::open(dds_entity_t parent, dds_entity_t topic, const std::string& match_id) {
  match_id_ = match_id;
  reader_ = net::make_reader(parent, topic, net::QosKind::KiteOfferReader);
}

void KiteOffers::take(double now_s) {
  for (auto it = held_.begin(); it != held_.end();)
    it = now_s - it->second.at_s > kOfferLife_s ? held_.erase(it) : std::next(it);
  void* samples[8] = {nullptr};
  dds_sample_info_t infos[8];
  for (;;) {
    const dds_return_t n = dds_take(reader_, samples, infos, 8, 8);
    if (n <= 0) break;
    for (int k = 0; k < n; ++k) {
      if (!infos[k].valid_data) continue;
      const auto* o = static_cast<const kenka_net_KiteOffer*>(samples[k]);
      if (std::strncmp(o->match_id, match_id_.c_str(), sizeof o->match_id) != 0) continue;  // another match's
      ++counters_.offers;
      // Cyclone holds a sequence to its bound as it reads it; the check stands beside it all
      // the same, before a byte is copied.
      if (o->picture._length > kenka_net_kMaxPictureBytes || (o->picture._length && !o->picture._buffer)) {
        ++counters_.malformed;
        continue;
      }
      if (!net::authentic(*o, scratch_)) {
        ++counters_.forged;
        continue;
      }
      const net::PublicKey key = net::key_of(o->client_sign_key);
      if (!held_.count(key) && held_.size() >= kMaxOffers) {
        auto oldest = std::min_element(held_.begin(), held_.end(),
                                       [](const auto& a, const auto& b) { return a.second.at_s < b.second.at_s; });
        held_.erase(oldest);
        ++counters_.dropped;
      }
      Held& h = held_[key];
      h.serial = o->serial;
      h.at_s = now_s;
      h.kite.name.assign(o->kite, strnlen(o->kite, sizeof o->kite));
      h.kite.design.assign(o->design, strnlen(o->design, sizeof o->design));
      h.kite.picture.assign(reinterpret_cast<const char*>(o->picture._buffer), o->picture._length);
    }
    dds_return_loan(reader_, samples, n);
  }
}

std::string KiteOffers::claim(const net::PublicKey& key, std::uint64_t serial, OwnKite& out) {
  const auto it = held_.find(key);
  if (it == held_.end() || it->second.serial != serial) {
    ++counters_.refused;
    return "the host has not got your kite (its offer comes before the request): try again";
  }
  const OwnKite& k = it->second.kite;
  const std::string why = own_kite_problem(k);
  if (!why.empty()) {
    ++counters_.refused;
    return "your kite: " + why;
  }
  out = k;
  held_.erase(it);
  ++counters_.claimed;
  return "";
}

}  // namespace kenka::server
