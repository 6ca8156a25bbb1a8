#pragma once
// A sample's CDR bytes (with their encapsulation header, as DDS and an MCAP "cdr" channel carry
// them) decoded into the generated type, for readers of recordings (ilm_mcap_log, the monitor's
// replay).

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstring>
#include <exception>

namespace ilm::dds {

/// False when the bytes do not decode (too short, a sequence past its bound).
template <class T, class PubSubType>
bool decode_cdr(const std::uint8_t* data, std::size_t size, T& out) {
  static PubSubType type;  // stateless for deserialize(): one per type is enough
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  try {
    return type.deserialize(&payload, &out);
  } catch (const std::exception&) {  // Fast CDR throws for a buffer that ends too soon
    return false;
  }
}

}  // namespace ilm::dds
