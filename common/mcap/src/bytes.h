#pragma once
// Little-endian encoding and bounds-checked decoding of MCAP fields (private to adcs_mcap).

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "adcs/mcap/records.h"

namespace adcs::mcap::detail {

using Bytes = std::vector<std::uint8_t>;

template <typename T>
void PutLe(Bytes& out, T value) {
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(value) >> (8 * i)));
  }
}
inline void PutBytes(Bytes& out, std::span<const std::uint8_t> bytes) {
  out.insert(out.end(), bytes.begin(), bytes.end());
}
inline void PutString(Bytes& out, std::string_view s) {
  PutLe<std::uint32_t>(out, static_cast<std::uint32_t>(s.size()));
  out.insert(out.end(), s.begin(), s.end());
}
inline void PutMap(Bytes& out, const KeyValueMap& map) {
  std::uint64_t length = 0;
  for (const auto& [k, v] : map) length += 8 + k.size() + v.size();
  PutLe<std::uint32_t>(out, static_cast<std::uint32_t>(length));
  for (const auto& [k, v] : map) {
    PutString(out, k);
    PutString(out, v);
  }
}
// Overwrites 8 bytes at `at` (a length known only after the body).
inline void PatchU64(Bytes& out, std::size_t at, std::uint64_t value) {
  for (std::size_t i = 0; i < 8; ++i) out[at + i] = static_cast<std::uint8_t>(value >> (8 * i));
}

template <typename T>
T GetLe(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return static_cast<T>(v);
}

// Reads the fields of one record body; a field past the end throws Error naming the field and its
// byte offset in the file (base is the body's offset in the file).
class Cursor {
 public:
  Cursor(std::span<const std::uint8_t> body, std::uint64_t base) : body_(body), base_(base) {}

  template <typename T>
  T Get(const char* field) {
    Need(sizeof(T), field);
    const T v = GetLe<T>(body_.data() + pos_);
    pos_ += sizeof(T);
    return v;
  }
  std::span<const std::uint8_t> Take(std::uint64_t n, const char* field) {
    Need(n, field);
    const auto s = body_.subspan(pos_, n);
    pos_ += n;
    return s;
  }
  std::string String(const char* field) {
    const auto n = Get<std::uint32_t>(field);
    const auto s = Take(n, field);
    return {s.begin(), s.end()};
  }
  KeyValueMap Map(const char* field) {
    const auto n = Get<std::uint32_t>(field);
    Cursor inner(Take(n, field), Offset() - n);
    KeyValueMap map;
    while (!inner.AtEnd()) {
      std::string k = inner.String(field);
      map[std::move(k)] = inner.String(field);
    }
    return map;
  }
  std::span<const std::uint8_t> Rest() { return Take(body_.size() - pos_, "rest"); }
  bool AtEnd() const { return pos_ == body_.size(); }
  std::uint64_t Offset() const { return base_ + pos_; }

 private:
  void Need(std::uint64_t n, const char* field) const {
    if (n > body_.size() - pos_) {
      throw Error("field " + std::string(field) + " needs " + std::to_string(n) +
                      " bytes at byte " + std::to_string(base_ + pos_) + ", the record has " +
                      std::to_string(body_.size() - pos_) + " left",
                  base_ + pos_);
    }
  }
  std::span<const std::uint8_t> body_;
  std::uint64_t base_;
  std::uint64_t pos_{0};
};

}  // namespace adcs::mcap::detail
