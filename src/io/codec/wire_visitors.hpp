// Internal: generic encoder/decoder visitors that walk message_fields.hpp over a WireWriter or
// WireReader. Include only from codec .cpp files.
#pragma once

#include <array>
#include <cstddef>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "io/codec/message_fields.hpp"
#include "io/codec/wire_stream.hpp"

namespace frlio::io::codec::detail {

template <class T>
struct IsStdArray : std::false_type {};
template <class E, std::size_t N>
struct IsStdArray<std::array<E, N>> : std::true_type {};
template <class T>
struct IsStdVector : std::false_type {};
template <class E, class A>
struct IsStdVector<std::vector<E, A>> : std::true_type {};

/// Wire dialect: ROS 1 adds `uint32 seq` to Header and sends Time as two uint32.
enum class Dialect { kCdr, kRos1 };

/// Least number of bytes a T can occupy on the wire (alignment ignored: it only adds bytes).
/// Bounds sequence counts before allocating.
template <Dialect D>
class MinSizeVisitor {
 public:
  template <class T>
  void operator()(const char*, const T& v) {
    add(v);
  }
  template <class T>
  void add(const T& v) {
    if constexpr (std::is_arithmetic_v<T>) {
      bytes += sizeof(T);
    } else if constexpr (std::is_same_v<T, std::string>) {
      bytes += D == Dialect::kCdr ? 5 : 4;
    } else if constexpr (IsStdArray<T>::value) {
      for (const auto& e : v) add(e);
    } else if constexpr (IsStdVector<T>::value) {
      bytes += 4;
    } else {
      if constexpr (D == Dialect::kRos1 && std::is_same_v<T, msg::Header>) bytes += 4;
      Fields<T>::apply(*this, v);
    }
  }
  std::size_t bytes = 0;
};

template <Dialect D, class T>
std::size_t min_wire_size() {
  MinSizeVisitor<D> v;
  v.add(T{});
  return v.bytes;
}

/// Writes a message. For ROS 1 the first (outermost) Header gets `header_seq`, nested ones 0.
template <Dialect D>
class EncodeVisitor {
 public:
  EncodeVisitor(WireWriter& w, uint32_t header_seq) : w_(w), header_seq_(header_seq) {}

  template <class T>
  void operator()(const char*, const T& v) {
    encode(v);
  }

  template <class T>
  void encode(const T& v) {
    if constexpr (std::is_arithmetic_v<T>) {
      w_.write(v);
    } else if constexpr (std::is_same_v<T, std::string>) {
      w_.write_string(v);
    } else if constexpr (IsStdArray<T>::value) {
      using E = typename T::value_type;
      if constexpr (std::is_arithmetic_v<E> && !std::is_same_v<E, bool>) {
        w_.write_array(v.data(), v.size());
      } else {
        for (const auto& e : v) encode(e);
      }
    } else if constexpr (IsStdVector<T>::value) {
      using E = typename T::value_type;
      w_.write_count(v.size());
      if constexpr (std::is_arithmetic_v<E> && !std::is_same_v<E, bool>) {
        w_.write_array(v.data(), v.size());
      } else {
        for (const auto& e : v) encode(e);
      }
    } else if constexpr (D == Dialect::kRos1 && std::is_same_v<T, msg::Time>) {
      w_.write(static_cast<uint32_t>(v.sec));  // ROS 1 time is unsigned
      w_.write(v.nanosec);
    } else if constexpr (D == Dialect::kRos1 && std::is_same_v<T, msg::Header>) {
      w_.write(first_header_ ? header_seq_ : uint32_t{0});
      first_header_ = false;
      encode(v.stamp);
      w_.write_string(v.frame_id);
    } else {
      Fields<T>::apply(*this, v);
    }
  }

 private:
  WireWriter& w_;
  uint32_t header_seq_;
  bool first_header_ = true;
};

/// Reads a message, keeping a path of field names so a failure names "points[3].x".
template <Dialect D>
class DecodeVisitor {
 public:
  /// bulk_points = false forces the per-field path everywhere (tests compare the two).
  explicit DecodeVisitor(WireReader& r, bool bulk_points = true) : r_(r), bulk_(bulk_points) {}

  template <class T>
  void operator()(const char* name, T& v) {
    if (!r_.ok()) return;
    push(name, -1);
    decode(v);
    pop();
  }

  template <class T>
  void decode(T& v) {
    if constexpr (std::is_arithmetic_v<T>) {
      check(r_.read(v));
    } else if constexpr (std::is_same_v<T, std::string>) {
      check(r_.read_string(v));
    } else if constexpr (IsStdArray<T>::value) {
      using E = typename T::value_type;
      if constexpr (std::is_arithmetic_v<E> && !std::is_same_v<E, bool>) {
        check(r_.read_array(v.data(), v.size()));
      } else {
        decode_elements(v.data(), v.size());
      }
    } else if constexpr (IsStdVector<T>::value) {
      using E = typename T::value_type;
      uint32_t n = 0;
      if (!check(r_.read_count(n, min_wire_size<D, E>()))) return;
      // n is bounded by the remaining bytes here, so these allocations are bounded by the input.
      v.resize(n);
      if constexpr (std::is_arithmetic_v<E> && !std::is_same_v<E, bool>) {
        check(r_.read_array(v.data(), n));
      } else if constexpr (std::is_same_v<E, msg::CustomPoint>) {
        if (!decode_custom_points(v.data(), n)) decode_elements(v.data(), n);
      } else {
        decode_elements(v.data(), n);
      }
    } else if constexpr (D == Dialect::kRos1 && std::is_same_v<T, msg::Time>) {
      uint32_t sec = 0;
      if (check(r_.read(sec))) v.sec = static_cast<int32_t>(sec);
      check(r_.read(v.nanosec));
    } else if constexpr (D == Dialect::kRos1 && std::is_same_v<T, msg::Header>) {
      uint32_t seq = 0;
      if (check(r_.read(seq)) && depth_ <= 1) header_seq = seq;
      (*this)("stamp", v.stamp);
      (*this)("frame_id", v.frame_id);
    } else {
      Fields<T>::apply(*this, v);
    }
  }

  /// Dotted path of the field that failed first ("" if none).
  [[nodiscard]] const std::string& failed_path() const { return failed_path_; }
  uint32_t header_seq = 0;  ///< seq of the outermost ROS 1 Header

 private:
  template <class E>
  void decode_elements(E* data, std::size_t n) {
    for (std::size_t i = 0; i < n && r_.ok(); ++i) {
      push(nullptr, static_cast<int64_t>(i));
      decode(data[i]);
      pop();
    }
  }
  // Livox points are most of a replay's decode time. When the whole sequence is there in host
  // byte order, one loop copies it (CDR and host structs even share the 20-byte stride: one
  // memcpy). Otherwise the checked per-field path runs and names the failing element, so errors
  // are unchanged. The values are the same either way (tests/io/codec: fast equals generic).
  bool decode_custom_points(msg::CustomPoint* data, std::size_t n) {
    constexpr std::size_t kPacked = 19;  // u32 offset_time, 3 × f32, 3 × u8
    const WireLayout& layout = r_.layout();
    if (!bulk_ || n == 0 || !host_matches(layout.endian)) return false;
    if (layout.aligned && ((r_.offset() - layout.origin) & 3u) != 0) return false;
    const std::size_t stride = layout.aligned ? 20 : kPacked;  // CDR pads to the next u32
    const std::size_t bytes = stride * (n - 1) + kPacked;
    const uint8_t* p = r_.peek(bytes);
    if (p == nullptr) return false;
    if (stride == sizeof(msg::CustomPoint) && kHostCustomPointIsWireLayout) {
      std::memcpy(static_cast<void*>(data), p, bytes);
    } else {
      for (std::size_t i = 0; i < n; ++i, p += stride) {
        msg::CustomPoint& c = data[i];
        std::memcpy(&c.offset_time, p, 4);
        std::memcpy(&c.x, p + 4, 4);
        std::memcpy(&c.y, p + 8, 4);
        std::memcpy(&c.z, p + 12, 4);
        c.reflectivity = p[16];
        c.tag = p[17];
        c.line = p[18];
      }
    }
    r_.advance(bytes);
    return true;
  }
  static constexpr bool kHostCustomPointIsWireLayout =
      sizeof(msg::CustomPoint) == 20 && offsetof(msg::CustomPoint, x) == 4 &&
      offsetof(msg::CustomPoint, y) == 8 && offsetof(msg::CustomPoint, z) == 12 &&
      offsetof(msg::CustomPoint, reflectivity) == 16 && offsetof(msg::CustomPoint, tag) == 17 &&
      offsetof(msg::CustomPoint, line) == 18;

  bool check(bool good) {
    if (!good && failed_path_.empty()) {
      for (int i = 0; i < depth_ && i < kMaxDepth; ++i) {
        if (path_[i].name == nullptr) {
          failed_path_ += '[';  // appended piecewise: GCC 12 -Wrestrict false positive on "[" + s
          failed_path_ += std::to_string(path_[i].index);
          failed_path_ += ']';
        } else {
          if (!failed_path_.empty()) failed_path_ += '.';
          failed_path_ += path_[i].name;
        }
      }
    }
    return good;
  }
  void push(const char* name, int64_t index) {
    if (depth_ < kMaxDepth) path_[depth_] = {name, index};
    ++depth_;
  }
  void pop() { --depth_; }

  struct PathEntry {
    const char* name;
    int64_t index;
  };
  static constexpr int kMaxDepth = 16;
  WireReader& r_;
  bool bulk_ = true;
  PathEntry path_[kMaxDepth]{};
  int depth_ = 0;
  std::string failed_path_;
};

}  // namespace frlio::io::codec::detail
