// PointCloud2View and build_point_cloud2 (see point_cloud2_access.hpp).
#include "io/codec/point_cloud2_access.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "io/codec/cdr.hpp"
#include "io/codec/wire_stream.hpp"

namespace frlio::io::codec {

namespace {

using msg::PointField;

template <class T>
T load(const uint8_t* p, bool swap) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return swap ? detail::byteswap_value(v) : v;
}

/// Absolute Livox `timestamp` values are ns since the epoch (~1.7e18); Hesai's are s (~1.7e9).
constexpr double kNanosecondMagnitude = 1e14;

}  // namespace

std::size_t datatype_size(uint8_t datatype) {
  switch (datatype) {
    case PointField::kInt8:
    case PointField::kUint8:
      return 1;
    case PointField::kInt16:
    case PointField::kUint16:
      return 2;
    case PointField::kInt32:
    case PointField::kUint32:
    case PointField::kFloat32:
      return 4;
    case PointField::kFloat64:
      return 8;
    default:
      return 0;
  }
}

PointCloud2View::PointCloud2View(const msg::PointCloud2& cloud) : cloud_(cloud) {
  status_ = check_consistency(cloud);  // row_step and data size, as the decoders check
  if (!ok()) return;
  num_points_ = static_cast<std::size_t>(uint64_t{cloud.width} * cloud.height);
  const char* names[] = {"x", "y", "z"};
  FieldRef* refs[] = {&x_, &y_, &z_};
  for (int k = 0; k < 3; ++k) {
    auto f = find(names[k]);
    if (!f) {
      status_ =
          DecodeResult::inconsistent("fields", std::string("no usable field '") + names[k] + "'");
      num_points_ = 0;
      return;
    }
    *refs[k] = *f;
  }
  intensity_ = find("intensity");
  if (!intensity_) intensity_ = find("reflectivity");
  ring_ = find("ring");
  if (!ring_) ring_ = find("line");
  if (!ring_) ring_ = find("channel");
}

std::optional<FieldRef> PointCloud2View::find(std::string_view name) const {
  for (const PointField& f : cloud_.fields) {
    if (f.name != name) continue;
    const std::size_t size = datatype_size(f.datatype);
    // Only the first element of a count > 1 field is read, so it alone must fit.
    if (size == 0 || f.count == 0 || uint64_t{f.offset} + size > cloud_.point_step) {
      return std::nullopt;
    }
    return FieldRef{f.offset, f.datatype, f.name};
  }
  return std::nullopt;
}

double PointCloud2View::read(const FieldRef& field, std::size_t i) const {
  const std::size_t row = cloud_.width == 0 ? 0 : i / cloud_.width;
  const std::size_t col = cloud_.width == 0 ? 0 : i % cloud_.width;
  const uint8_t* p = cloud_.data.data() + row * std::size_t{cloud_.row_step} +
                     col * std::size_t{cloud_.point_step} + field.offset;
  const bool swap = cloud_.is_bigendian != (std::endian::native == std::endian::big);
  switch (field.datatype) {
    case PointField::kInt8:
      return load<int8_t>(p, false);
    case PointField::kUint8:
      return load<uint8_t>(p, false);
    case PointField::kInt16:
      return load<int16_t>(p, swap);
    case PointField::kUint16:
      return load<uint16_t>(p, swap);
    case PointField::kInt32:
      return load<int32_t>(p, swap);
    case PointField::kUint32:
      return load<uint32_t>(p, swap);
    case PointField::kFloat32:
      return load<float>(p, swap);
    case PointField::kFloat64:
      return load<double>(p, swap);
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

PointTimeField PointCloud2View::time_field(const PointTimePolicy& policy) const {
  PointTimeField out;
  if (!ok() || policy.mode == PointTimePolicy::Mode::kIgnore) return out;

  struct Candidate {
    const char* name;
    PointTimeBase base;
    double scale_to_ns;
  };
  // Velodyne `time` (s), Ouster `t` (ns), Livox `offset_time` (ns), Nebula `time_stamp` (ns) are
  // relative to header.stamp; `timestamp` (Hesai s / Livox ns) is absolute.
  constexpr Candidate kCandidates[] = {
      {"time", PointTimeBase::kRelative, 1e9},        {"t", PointTimeBase::kRelative, 1.0},
      {"offset_time", PointTimeBase::kRelative, 1.0}, {"time_stamp", PointTimeBase::kRelative, 1.0},
      {"timestamp", PointTimeBase::kAbsolute, 1e9},
  };
  std::optional<FieldRef> ref;
  Candidate chosen{"", PointTimeBase::kNone, 0};
  if (!policy.field_name.empty()) {
    ref = find(policy.field_name);
    for (const Candidate& c : kCandidates) {
      if (policy.field_name == c.name) chosen = c;
    }
    if (chosen.base == PointTimeBase::kNone) chosen = {"", PointTimeBase::kRelative, 1e9};
  } else {
    for (const Candidate& c : kCandidates) {
      ref = find(c.name);
      if (ref) {
        chosen = c;
        break;
      }
    }
  }
  if (!ref) return out;
  out.field = *ref;
  if (policy.mode == PointTimePolicy::Mode::kRelativeUnit) {
    constexpr double kUnitToNs[] = {1e9, 1e6, 1e3, 1.0};
    out.base = PointTimeBase::kRelative;
    out.scale_to_ns = kUnitToNs[static_cast<int>(policy.unit) & 3];
    return out;
  }
  out.base = chosen.base;
  out.scale_to_ns = chosen.scale_to_ns;
  if (out.base == PointTimeBase::kAbsolute) {
    for (std::size_t i = 0; i < num_points_; ++i) {
      const double v = read(*ref, i);
      if (std::isfinite(v)) {
        if (std::fabs(v) > kNanosecondMagnitude) out.scale_to_ns = 1.0;
        break;
      }
    }
  }
  return out;
}

std::optional<int64_t> PointCloud2View::point_time_ns(const PointTimeField& tf, std::size_t i,
                                                      int64_t header_stamp_ns) const {
  if (tf.base == PointTimeBase::kNone) return header_stamp_ns;
  const double v = read(tf.field, i);
  if (!std::isfinite(v)) return std::nullopt;
  const double ns = v * tf.scale_to_ns;
  // Guard the int64 conversion (|t| < ~292 years in ns).
  if (!(std::fabs(ns) < 9.2e18)) return std::nullopt;
  const auto t = static_cast<int64_t>(std::llround(ns));
  return tf.base == PointTimeBase::kRelative ? header_stamp_ns + t : t;
}

msg::PointCloud2 build_point_cloud2(const msg::Header& header, std::span<const XyziPoint> points,
                                    std::span<const float> time_offset_s) {
  const bool with_time = !time_offset_s.empty();
  if (with_time && time_offset_s.size() != points.size()) {
    throw std::invalid_argument("build_point_cloud2: time_offset_s size != points size");
  }
  msg::PointCloud2 c;
  c.header = header;
  c.height = 1;
  c.width = static_cast<uint32_t>(points.size());
  c.fields = {{"x", 0, PointField::kFloat32, 1},
              {"y", 4, PointField::kFloat32, 1},
              {"z", 8, PointField::kFloat32, 1},
              {"intensity", 12, PointField::kFloat32, 1}};
  if (with_time) c.fields.push_back({"time", 16, PointField::kFloat32, 1});
  c.is_bigendian = false;
  c.point_step = with_time ? 20 : 16;
  c.row_step = c.point_step * c.width;
  c.is_dense = true;
  c.data.resize(std::size_t{c.row_step});
  auto put = [](uint8_t* dst, float v) {
    if constexpr (std::endian::native == std::endian::big) v = detail::byteswap_value(v);
    std::memcpy(dst, &v, 4);
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    uint8_t* p = c.data.data() + i * c.point_step;
    put(p, points[i].x);
    put(p + 4, points[i].y);
    put(p + 8, points[i].z);
    put(p + 12, points[i].intensity);
    if (with_time) put(p + 16, time_offset_s[i]);
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y) || !std::isfinite(points[i].z)) {
      c.is_dense = false;
    }
  }
  return c;
}

}  // namespace frlio::io::codec
