// A kenka IDL sample received as Cyclone DDS 0.10 receives one (issue #34, tests/fuzz/README.md):
// the bytes of a DATA submessage's payload, a 4-byte encapsulation header and the CDR, through
// the steps of serdata_default_from_ser_common and serdata_default_to_sample_cdr
// (src/core/ddsi/src/ddsi_serdata_default.c at tag 0.10.2): the header's identifier checked and
// its padding taken off, dds_stream_normalize (the bounds, lengths and byte order checked and
// swapped in place), the key extracted (dds_stream_extract_key_from_data), then the sample read
// (dds_stream_read_sample). The sertype is built from the generated descriptor as
// ddsi_sertype_default_init builds it, but for the serdata pool, which only allocation uses,
// and without a domain (no participant, no network). All of it is libddsc's exported API
// (dds/ddsi/ddsi_cdrstream.h).
#pragma once

#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/ddsi_serdata_default.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

namespace kenka::fuzz {

class CdrType {
 public:
  explicit CdrType(const dds_topic_descriptor_t& desc) : desc_(desc) {
    std::memset(&st_, 0, sizeof st_);
    enum ddsi_sertype_extensibility ext;
    if (!dds_stream_extensibility(desc.m_ops, &ext)) std::abort();
    st_.encoding_format = ddsi_sertype_extensibility_enc_format(ext);
    st_.write_encoding_version = CDR_ENC_VERSION_1;  // the default data representation: XCDR1
    st_.type.size = desc.m_size;
    st_.type.align = desc.m_align;
    st_.type.flagset = desc.m_flagset;
    keys_.resize(desc.m_nkeys);
    for (std::uint32_t i = 0; i < desc.m_nkeys; ++i) {
      keys_[i].ops_offs = desc.m_keys[i].m_offset;
      keys_[i].idx = desc.m_keys[i].m_idx;
    }
    st_.type.keys.nkeys = desc.m_nkeys;
    st_.type.keys.keys = keys_.data();
    st_.type.ops.nops = dds_stream_countops(desc.m_ops, desc.m_nkeys, desc.m_keys);
    st_.type.ops.ops = const_cast<std::uint32_t*>(desc.m_ops);
    // Both representations are allowed where the IDL restricts neither (as kenka.idl does not).
    st_.opt_size_xcdr1 = dds_stream_check_optimize(&st_.type, CDR_ENC_VERSION_1);
    st_.opt_size_xcdr2 = dds_stream_check_optimize(&st_.type, CDR_ENC_VERSION_2);
  }
  CdrType(const CdrType&) = delete;
  CdrType& operator=(const CdrType&) = delete;

  const dds_topic_descriptor_t& desc() const { return desc_; }
  const ddsi_sertype_default* sertype() const { return &st_; }

  // `payload`: the encapsulation header and the CDR. Fills `sample` (zeroed, desc().m_size
  // bytes) and returns true where DDS would deliver it; false where DDS drops it.
  bool receive(const std::uint8_t* payload, std::size_t size, void* sample) const {
    if (size < 4 || size > (1u << 24)) return false;
    CDRHeader hdr;
    std::memcpy(&hdr, payload, sizeof hdr);
    if (!valid_id(hdr.identifier)) return false;
    // A copy of exactly the data's size (so that AddressSanitizer sees a read past it), aligned
    // at least as DDS's serdata holds it (its `data` member, 8-aligned).
    const std::uint32_t pos = static_cast<std::uint32_t>(size - 4);
    const std::unique_ptr<unsigned char[]> store(new unsigned char[pos ? pos : 1]);
    unsigned char* const data = store.get();
    std::memcpy(data, payload + 4, pos);
    const bool bswap = !CDR_ENC_IS_NATIVE(hdr.identifier);
    hdr.identifier = CDR_ENC_TO_NATIVE(hdr.identifier);
    const std::uint32_t pad = ddsrt_fromBE2u(hdr.options) & 2;
    const std::uint32_t xcdr = ddsi_sertype_enc_id_xcdr_version(hdr.identifier);
    if (ddsi_sertype_enc_id_enc_format(hdr.identifier) != st_.encoding_format) return false;
    std::uint32_t actual = 0;
    if (pos < pad) return false;
    if (!dds_stream_normalize(data, pos - pad, bswap, xcdr, &st_, false, &actual)) return false;
    {
      dds_istream_t is;
      dds_istream_init(&is, actual, data, xcdr);
      dds_ostream_t os;
      dds_ostream_init(&os, 0, CDR_ENC_VERSION_2);
      const bool ok = dds_stream_extract_key_from_data(&is, &os, &st_);
      dds_ostream_fini(&os);
      dds_istream_fini(&is);
      if (!ok) return false;
    }
    dds_istream_t is;
    dds_istream_init(&is, pos, data, xcdr);
    dds_stream_read_sample(&is, sample, &st_);
    dds_istream_fini(&is);
    return true;
  }

  // Frees what receive() allocated in `sample` (strings, sequences' buffers).
  void free_contents(void* sample) const { dds_stream_free_sample(sample, desc_.m_ops); }

  // The sample as a DDS writer would send it (XCDR1, little-endian, padded to 4 bytes with the
  // padding in the header's options): for the seed tool.
  std::vector<std::uint8_t> write(const void* sample) const {
    dds_ostreamLE_t os;
    dds_ostreamLE_init(&os, 0, CDR_ENC_VERSION_1);
    if (!dds_stream_write_sampleLE(&os, sample, &st_)) std::abort();
    std::vector<std::uint8_t> out(4);
    const std::uint32_t n = os.x.m_index, pad = (4 - n % 4) % 4;
    const std::uint16_t id = CDR_LE, options = ddsrt_toBE2u(static_cast<std::uint16_t>(pad));
    std::memcpy(out.data(), &id, 2);
    std::memcpy(out.data() + 2, &options, 2);
    out.insert(out.end(), os.x.m_buffer, os.x.m_buffer + n);
    out.insert(out.end(), pad, 0);
    dds_ostreamLE_fini(&os);
    return out;
  }

 private:
  // ddsi_serdata_default.c's is_valid_xcdr_id: PL_CDR version 1 is for discovery data only.
  static bool valid_id(unsigned short id) {
    return id == CDR_LE || id == CDR_BE || id == CDR2_LE || id == CDR2_BE || id == D_CDR2_LE || id == D_CDR2_BE ||
           id == PL_CDR2_LE || id == PL_CDR2_BE;
  }
  const dds_topic_descriptor_t& desc_;
  ddsi_sertype_default st_;
  std::vector<ddsi_sertype_default_desc_key_t> keys_;
};

}  // namespace kenka::fuzz
