// Bounded byte streams for the two message wire formats: XCDR1 (ROS 2) and ROS 1 serialization.
//
// Hand-written instead of Debian's libfastcdr-dev (1.0.26): fastcdr throws exceptions on
// truncation (NotEnoughMemoryException), resizes std::string/std::vector from the untrusted length
// before checking it against the buffer, does not speak ROS 1, and its message types come from
// fastddsgen-generated code. We need a bounds-checked, allocation-bounded decoder that returns a
// status (offset, field, problem), picks the byte order at run time from the encapsulation header,
// and serializes our plain structs directly. Both formats are small:
//  - XCDR1 (@final types): 4-byte header 00 01 00 00 (LE) / 00 00 00 00 (BE); natural alignment
//    measured from the byte after the header, 8-byte types aligned to 8; string = u32 length
//    incl. NUL + bytes + NUL; sequence = u32 count + elements; fixed arrays have no prefix.
//  - ROS 1: little-endian, no header, no padding; string = u32 length + bytes (no NUL).
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "io/codec/decode_result.hpp"

namespace frlio::io::codec {

/// Byte order of a CDR stream.
enum class Endian : uint8_t { kLittle, kBig };

/// Size of the CDR encapsulation header (00 01 00 00 = CDR_LE, 00 00 00 00 = CDR_BE).
inline constexpr std::size_t kCdrHeaderSize = 4;

/// How a format lays out values (shared by writer and reader).
struct WireLayout {
  Endian endian = Endian::kLittle;
  bool aligned = true;      ///< natural alignment (CDR) or packed (ROS 1)
  bool nul_strings = true;  ///< string length counts a trailing NUL (CDR) or not (ROS 1)
  std::size_t origin = 0;   ///< buffer offset alignment is measured from
};

namespace detail {
template <class T>
T byteswap_value(T v) {
  static_assert(std::is_trivially_copyable_v<T>);
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  std::memcpy(&v, b, sizeof(T));
  return v;
}
inline bool host_matches(Endian e) {
  return (e == Endian::kLittle) == (std::endian::native == std::endian::little);
}
}  // namespace detail

/// Appends values to a byte vector following a WireLayout.
class WireWriter {
 public:
  WireWriter(std::vector<uint8_t>& out, WireLayout layout) : out_(out), layout_(layout) {}

  template <class T>
  requires std::is_arithmetic_v<T>
  void write(T v) {
    align(sizeof(T));
    if (!detail::host_matches(layout_.endian)) v = detail::byteswap_value(v);
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    out_.insert(out_.end(), p, p + sizeof(T));
  }
  void write(bool v) { out_.push_back(v ? 1 : 0); }
  /// Elements of a fixed array or the body of a sequence (no count prefix).
  template <class T>
  requires std::is_arithmetic_v<T>
  void write_array(const T* data, std::size_t n) {
    if (n == 0) return;
    align(sizeof(T));
    if (sizeof(T) == 1 || detail::host_matches(layout_.endian)) {
      const auto* p = reinterpret_cast<const uint8_t*>(data);
      out_.insert(out_.end(), p, p + n * sizeof(T));
    } else {
      for (std::size_t i = 0; i < n; ++i) write(data[i]);
    }
  }
  void write_string(std::string_view s);
  /// u32 element count. Throws std::length_error if n > UINT32_MAX (a caller bug).
  void write_count(std::size_t n);
  [[nodiscard]] const WireLayout& layout() const { return layout_; }
  [[nodiscard]] std::size_t size() const { return out_.size(); }

 private:
  void align(std::size_t n);
  std::vector<uint8_t>& out_;
  WireLayout layout_;
};

/// Reads values from a span following a WireLayout. Every read checks the remaining length first;
/// the first failure is sticky (later reads return false and leave outputs untouched) and is
/// reported by result(). Never allocates more than the remaining bytes can justify.
class WireReader {
 public:
  WireReader(std::span<const uint8_t> bytes, WireLayout layout)
      : bytes_(bytes), pos_(layout.origin), layout_(layout) {}

  [[nodiscard]] bool ok() const { return result_.ok(); }
  [[nodiscard]] const DecodeResult& result() const { return result_; }
  [[nodiscard]] const WireLayout& layout() const { return layout_; }
  [[nodiscard]] std::size_t offset() const { return pos_; }
  [[nodiscard]] std::size_t remaining() const { return bytes_.size() - pos_; }

  template <class T>
  requires std::is_arithmetic_v<T>
  bool read(T& v, std::string_view field = {}) {
    if (!align(sizeof(T), field)) return false;
    if (sizeof(T) > remaining()) {  // hot path: no division for single values
      return need_elements(1, sizeof(T), DecodeError::kTruncated, field);
    }
    T tmp;
    std::memcpy(&tmp, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    v = detail::host_matches(layout_.endian) ? tmp : detail::byteswap_value(tmp);
    return true;
  }
  bool read(bool& v, std::string_view field = {});
  template <class T>
  requires std::is_arithmetic_v<T>
  bool read_array(T* data, std::size_t n, std::string_view field = {}) {
    if (n == 0) return ok();
    if (!align(sizeof(T), field) || !need_elements(n, sizeof(T), DecodeError::kTruncated, field)) {
      return false;
    }
    std::memcpy(data, bytes_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    if (!detail::host_matches(layout_.endian) && sizeof(T) > 1) {
      for (std::size_t i = 0; i < n; ++i) data[i] = detail::byteswap_value(data[i]);
    }
    return true;
  }
  bool read_string(std::string& s, std::string_view field = {});
  /// Reads a sequence count and checks count * min_element_bytes <= remaining before anyone
  /// allocates (min_element_bytes: the least wire size one element can have, >= 1).
  bool read_count(uint32_t& n, std::size_t min_element_bytes, std::string_view field = {});

  /// The next n bytes when the reader is ok and they are all there, else nullptr. Neither
  /// advances nor records a failure: bulk fast paths peek, then advance() or fall back to the
  /// checked reads (which report the exact failure).
  [[nodiscard]] const uint8_t* peek(std::size_t n) const {
    return ok() && n <= remaining() ? bytes_.data() + pos_ : nullptr;
  }
  /// Skips n bytes that peek(n) returned.
  void advance(std::size_t n) { pos_ += n; }

  /// Records a failure at the current offset (the first one wins) and returns false.
  bool fail(DecodeError error, std::string_view field, std::string problem);
  /// Fails with kTrailingBytes if more than max_trailing bytes are left unread.
  bool finish(std::size_t max_trailing);

 private:
  bool align(std::size_t n, std::string_view field);
  bool need_elements(std::size_t count, std::size_t element_bytes, DecodeError error,
                     std::string_view field);

  std::span<const uint8_t> bytes_;
  std::size_t pos_ = 0;
  WireLayout layout_;
  DecodeResult result_;
};

/// Starts an XCDR1 message in `out` (cleared): writes the encapsulation header, returns the layout.
WireLayout begin_cdr(std::vector<uint8_t>& out, Endian endian);
/// Parses an XCDR1 encapsulation header. On failure the returned reader already holds the error.
WireReader open_cdr(std::span<const uint8_t> bytes);

/// Layout of ROS 1 serialization (little-endian, packed, strings without NUL).
inline constexpr WireLayout kRos1Layout{Endian::kLittle, false, false, 0};

}  // namespace frlio::io::codec
