#pragma once
// Plain CDR (XCDR1), little-endian, as ROS 2's rmw serialises messages and as MCAP's "cdr"
// message encoding stores them: a 4-byte encapsulation header (CDR_LE), then each field
// aligned to its own size (counted from after the header), strings as a uint32 length with
// the terminating NUL counted, sequences as a uint32 count then the elements. Not RT.

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace poise::mcap {

class CdrWriter final {
 public:
  CdrWriter() : b_{0x00, 0x01, 0x00, 0x00} {}

  template <typename T>
  void put(T v) {
    static_assert(std::is_arithmetic_v<T>);
    align(sizeof(T));
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));  // x86-64 and arm64: already little-endian
    b_.insert(b_.end(), raw, raw + sizeof(T));
  }
  void put_bool(bool v) { put(static_cast<uint8_t>(v ? 1 : 0)); }
  void put_string(const std::string& s) {
    put(static_cast<uint32_t>(s.size() + 1));
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
  }
  // T[] (a sequence): the count, then the elements.
  template <typename T>
  void put_sequence(const T* v, std::size_t n) {
    put(static_cast<uint32_t>(n));
    for (std::size_t i = 0; i < n; ++i) put(v[i]);
  }
  void put_strings(const std::vector<std::string>& v, std::size_t n) {
    put(static_cast<uint32_t>(n));
    for (std::size_t i = 0; i < n; ++i) put_string(v[i]);
  }
  // T[N] (an array): the elements only.
  template <typename T>
  void put_array(const T* v, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) put(v[i]);
  }

  const std::vector<uint8_t>& bytes() const { return b_; }

 private:
  void align(std::size_t n) {
    while ((b_.size() - 4) % n != 0) b_.push_back(0);
  }
  std::vector<uint8_t> b_;
};

}  // namespace poise::mcap
