#include "dds/sample_checks.hpp"
#include "dds/topic_types.hpp"

#include <cmath>

#include "io/codec/cdr.hpp"

namespace frlio::dds {
namespace {

// Appends the first non-finite field to `c` (keeps the first one found).
struct FiniteCheck {
  SampleCheck result;

  void scalar(const std::string& name, double v) {
    if (result.ok() && !std::isfinite(v)) {
      result.reject = SampleReject::kNonFinite;
      result.detail = name + (std::isnan(v) ? " is NaN" : " is infinite");
    }
  }
  void xyz(const std::string& name, const auto& v) {
    scalar(name + ".x", v.x);
    scalar(name + ".y", v.y);
    scalar(name + ".z", v.z);
  }
  void quat(const std::string& name, const io::msg::Quaternion& q) {
    xyz(name, q);
    scalar(name + ".w", q.w);
  }
  void pose(const std::string& name, const io::msg::Pose& p) {
    xyz(name + ".position", p.position);
    quat(name + ".orientation", p.orientation);
  }
  void twist(const std::string& name, const io::msg::Twist& t) {
    xyz(name + ".linear", t.linear);
    xyz(name + ".angular", t.angular);
  }
};

}  // namespace

const char* to_string(SampleReject reject) {
  switch (reject) {
    case SampleReject::kNone:
      return "none";
    case SampleReject::kDecode:
      return "decode";
    case SampleReject::kInconsistent:
      return "inconsistent";
    case SampleReject::kNonFinite:
      return "non_finite";
  }
  return "unknown";
}

template <io::codec::CodecMessage T>
SampleCheck check_finite(const T& m) {
  FiniteCheck c;
  using io::msg::CustomMsg, io::msg::Imu, io::msg::Odometry, io::msg::PoseStamped, io::msg::Path,
      io::msg::TFMessage;
  if constexpr (std::is_same_v<T, Imu>) {
    c.quat("orientation", m.orientation);
    c.xyz("angular_velocity", m.angular_velocity);
    c.xyz("linear_acceleration", m.linear_acceleration);
  } else if constexpr (std::is_same_v<T, Odometry>) {
    c.pose("pose.pose", m.pose.pose);
    c.twist("twist.twist", m.twist.twist);
  } else if constexpr (std::is_same_v<T, PoseStamped>) {
    c.pose("pose", m.pose);
  } else if constexpr (std::is_same_v<T, Path>) {
    for (std::size_t i = 0; i < m.poses.size() && c.result.ok(); ++i) {
      c.pose("poses[" + std::to_string(i) + "].pose", m.poses[i].pose);
    }
  } else if constexpr (std::is_same_v<T, TFMessage>) {
    for (std::size_t i = 0; i < m.transforms.size() && c.result.ok(); ++i) {
      const std::string n = "transforms[" + std::to_string(i) + "].transform";
      c.xyz(n + ".translation", m.transforms[i].transform.translation);
      c.quat(n + ".rotation", m.transforms[i].transform.rotation);
    }
  } else if constexpr (std::is_same_v<T, CustomMsg>) {
    for (std::size_t i = 0; i < m.points.size() && c.result.ok(); ++i) {
      c.xyz("points[" + std::to_string(i) + "]", m.points[i]);
    }
  }
  return c.result;
}

template <io::codec::CodecMessage T>
SampleCheck decode_and_check(std::span<const uint8_t> cdr, T& out) {
  const io::codec::DecodeResult d = io::codec::decode_cdr(cdr, out);
  if (d.error == io::codec::DecodeError::kInconsistent) {
    return {SampleReject::kInconsistent, d.message()};
  }
  if (!d.ok()) return {SampleReject::kDecode, d.message()};
  return check_finite(out);
}

// The topic types of type_support.cpp.
#define FRLIO_DDS_INSTANTIATE(Type)                                       \
  template SampleCheck check_finite<io::msg::Type>(const io::msg::Type&); \
  template SampleCheck decode_and_check<io::msg::Type>(std::span<const uint8_t>, io::msg::Type&);
FRLIO_DDS_FOR_EACH_TOPIC_TYPE(FRLIO_DDS_INSTANTIATE)
#undef FRLIO_DDS_INSTANTIATE

}  // namespace frlio::dds
