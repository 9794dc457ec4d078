#pragma once
/// @file
/// A sample's CDR bytes as Fast DDS puts them on the wire and the recorder into its file (the
/// 4-byte encapsulation header first, as TopicDataType::serialize writes it), and back. For
/// files and tests, not for a periodic loop: both allocate.

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <vector>

namespace adcs::idl {

/// The CDR bytes of `sample`; empty when the generated type cannot serialize it.
template <typename PubSubT>
std::vector<std::uint8_t> ToCdr(const typename PubSubT::type& sample) {
  PubSubT type;
  auto* data = const_cast<typename PubSubT::type*>(&sample);  // serialize() only reads it
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) return {};
  return {payload.data, payload.data + payload.length};
}

/// The sample in `bytes`; none when they do not decode as the generated type.
template <typename PubSubT>
std::optional<typename PubSubT::type> FromCdr(std::span<const std::uint8_t> bytes) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  typename PubSubT::type sample;
  if (!PubSubT().deserialize(&payload, &sample)) return std::nullopt;
  return sample;
}

}  // namespace adcs::idl
