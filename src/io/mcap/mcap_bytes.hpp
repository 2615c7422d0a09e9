// Little-endian encoding of MCAP primitives: bounds-checked reading cursor and appending writer.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace frlio::io::mcap {

static_assert(std::endian::native == std::endian::little,
              "the MCAP code copies little-endian integers directly");

/// Reads primitives from a byte range. A read past the end sets `ok() == false` and returns
/// zero/empty; callers check ok() once after a group of reads.
class ByteCursor {
 public:
  ByteCursor() = default;
  ByteCursor(const uint8_t* data, uint64_t size) : data_(data), size_(size) {}
  explicit ByteCursor(std::span<const uint8_t> bytes) : data_(bytes.data()), size_(bytes.size()) {}

  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] uint64_t position() const { return pos_; }
  [[nodiscard]] uint64_t remaining() const { return size_ - pos_; }
  [[nodiscard]] const uint8_t* current() const { return data_ + pos_; }

  template <typename T>
  T read() {
    T value{};
    if (!take(sizeof(T))) return value;
    std::memcpy(&value, data_ + pos_ - sizeof(T), sizeof(T));
    return value;
  }
  uint8_t u8() { return read<uint8_t>(); }
  uint16_t u16() { return read<uint16_t>(); }
  uint32_t u32() { return read<uint32_t>(); }
  uint64_t u64() { return read<uint64_t>(); }

  /// `n` raw bytes (empty span and ok()==false when fewer remain).
  std::span<const uint8_t> bytes(uint64_t n) {
    if (!take(n)) return {};
    return {data_ + pos_ - n, static_cast<size_t>(n)};
  }
  /// u32 length-prefixed bytes (MCAP String and Bytes with u32 length).
  std::string_view string() {
    const auto b = bytes(u32());
    return {reinterpret_cast<const char*>(b.data()), b.size()};
  }
  std::span<const uint8_t> bytes32() { return bytes(u32()); }
  std::span<const uint8_t> bytes64() { return bytes(u64()); }
  /// Everything left.
  std::span<const uint8_t> rest() { return bytes(remaining()); }
  void skip(uint64_t n) { take(n); }

 private:
  bool take(uint64_t n) {
    if (!ok_ || n > size_ - pos_) {
      ok_ = false;
      pos_ = size_;
      return false;
    }
    pos_ += n;
    return true;
  }

  const uint8_t* data_ = nullptr;
  uint64_t size_ = 0;
  uint64_t pos_ = 0;
  bool ok_ = true;
};

/// Appends primitives to a byte vector.
class ByteAppender {
 public:
  explicit ByteAppender(std::vector<uint8_t>& out) : out_(out) {}

  template <typename T>
  void put(T value) {
    const size_t at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &value, sizeof(T));
  }
  void u8(uint8_t v) { out_.push_back(v); }
  void u16(uint16_t v) { put(v); }
  void u32(uint32_t v) { put(v); }
  void u64(uint64_t v) { put(v); }
  void raw(std::span<const uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  void raw(std::string_view s) {
    out_.insert(out_.end(), reinterpret_cast<const uint8_t*>(s.data()),
                reinterpret_cast<const uint8_t*>(s.data()) + s.size());
  }
  void string(std::string_view s) {
    u32(static_cast<uint32_t>(s.size()));
    raw(s);
  }
  /// Starts a record: writes the opcode and a placeholder length; returns the length's position.
  size_t begin_record(uint8_t opcode) {
    u8(opcode);
    const size_t at = out_.size();
    u64(0);
    return at;
  }
  /// Fills the length written by begin_record with the bytes appended since.
  void end_record(size_t length_at) { patch_u64(length_at, out_.size() - length_at - 8); }
  /// Starts a u32 byte-length prefix (maps, arrays); returns its position.
  size_t begin_u32_length() {
    const size_t at = out_.size();
    u32(0);
    return at;
  }
  void end_u32_length(size_t at) {
    const auto n = static_cast<uint32_t>(out_.size() - at - 4);
    std::memcpy(out_.data() + at, &n, 4);
  }
  void patch_u64(size_t at, uint64_t v) { std::memcpy(out_.data() + at, &v, 8); }
  [[nodiscard]] size_t size() const { return out_.size(); }

 private:
  std::vector<uint8_t>& out_;
};

}  // namespace frlio::io::mcap
