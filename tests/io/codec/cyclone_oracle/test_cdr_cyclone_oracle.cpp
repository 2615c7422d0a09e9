// CDR byte-exactness against an independent implementation: Cyclone DDS 0.10 (the RMW ROS 2
// Humble/Jazzy use) serializes the rosidl-style @final IDL types; our encode_cdr must produce the
// same bytes for fixed samples and for randomly generated messages, in both byte orders.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "dds/ddsi/ddsi_cdrstream.h"
#include "io/codec/cdr.hpp"
#include "ros2_types.h"
#include "sample_messages.hpp"

namespace frlio::io::codec {
namespace {

using Bytes = std::vector<uint8_t>;

Bytes cyclone_serialize(const void* sample, const dds_topic_descriptor_t& desc, Endian e) {
  dds_ostream_t os;
  if (e == Endian::kLittle) {
    dds_ostreamLE_init(reinterpret_cast<dds_ostreamLE_t*>(&os), 0, 1);
    dds_stream_writeLE(reinterpret_cast<dds_ostreamLE_t*>(&os), static_cast<const char*>(sample),
                       desc.m_ops);
  } else {
    dds_ostreamBE_init(reinterpret_cast<dds_ostreamBE_t*>(&os), 0, 1);
    dds_stream_writeBE(reinterpret_cast<dds_ostreamBE_t*>(&os), static_cast<const char*>(sample),
                       desc.m_ops);
  }
  Bytes out(kCdrHeaderSize + os.m_index, 0);  // sized once (GCC 12 warns on insert-after-init)
  out[1] = e == Endian::kLittle ? 1 : 0;
  if (os.m_index > 0) std::memcpy(out.data() + kCdrHeaderSize, os.m_buffer, os.m_index);
  dds_ostream_fini(&os);
  return out;
}

// --- io::msg -> Cyclone C structs (strings point into the source message) ---
std_msgs_msg_dds__Header_ to_c(const msg::Header& h) {
  return {{h.stamp.sec, h.stamp.nanosec}, const_cast<char*>(h.frame_id.c_str())};
}
geometry_msgs_msg_dds__Quaternion_ to_c(const msg::Quaternion& q) {
  return {q.x, q.y, q.z, q.w};
}
geometry_msgs_msg_dds__Vector3_ to_c(const msg::Vector3& v) {
  return {v.x, v.y, v.z};
}
geometry_msgs_msg_dds__Pose_ to_c(const msg::Pose& p) {
  return {{p.position.x, p.position.y, p.position.z}, to_c(p.orientation)};
}
template <std::size_t N>
void copy(double (&dst)[N], const std::array<double, N>& src) {
  std::copy(src.begin(), src.end(), dst);
}

Bytes cyclone(const msg::Imu& m, Endian e) {
  sensor_msgs_msg_dds__Imu_ c{};
  c.header_ = to_c(m.header);
  c.orientation_ = to_c(m.orientation);
  copy(c.orientation_covariance_, m.orientation_covariance);
  c.angular_velocity_ = to_c(m.angular_velocity);
  copy(c.angular_velocity_covariance_, m.angular_velocity_covariance);
  c.linear_acceleration_ = to_c(m.linear_acceleration);
  copy(c.linear_acceleration_covariance_, m.linear_acceleration_covariance);
  return cyclone_serialize(&c, sensor_msgs_msg_dds__Imu__desc, e);
}

Bytes cyclone(const msg::Odometry& m, Endian e) {
  nav_msgs_msg_dds__Odometry_ c{};
  c.header_ = to_c(m.header);
  c.child_frame_id_ = const_cast<char*>(m.child_frame_id.c_str());
  c.pose_.pose_ = to_c(m.pose.pose);
  copy(c.pose_.covariance_, m.pose.covariance);
  c.twist_.twist_ = {to_c(m.twist.twist.linear), to_c(m.twist.twist.angular)};
  copy(c.twist_.covariance_, m.twist.covariance);
  return cyclone_serialize(&c, nav_msgs_msg_dds__Odometry__desc, e);
}

Bytes cyclone(const msg::PointCloud2& m, Endian e) {
  std::vector<sensor_msgs_msg_dds__PointField_> f;
  for (const auto& x : m.fields) {
    f.push_back({const_cast<char*>(x.name.c_str()), x.offset, x.datatype, x.count});
  }
  sensor_msgs_msg_dds__PointCloud2_ c{};
  c.header_ = to_c(m.header);
  c.height_ = m.height;
  c.width_ = m.width;
  c.fields_._length = c.fields_._maximum = static_cast<uint32_t>(f.size());
  c.fields_._buffer = f.data();
  c.is_bigendian_ = m.is_bigendian;
  c.point_step_ = m.point_step;
  c.row_step_ = m.row_step;
  c.data_._length = c.data_._maximum = static_cast<uint32_t>(m.data.size());
  c.data_._buffer = const_cast<uint8_t*>(m.data.data());
  c.is_dense_ = m.is_dense;
  return cyclone_serialize(&c, sensor_msgs_msg_dds__PointCloud2__desc, e);
}

Bytes cyclone(const msg::CustomMsg& m, Endian e) {
  std::vector<livox_ros_driver2_msg_dds__CustomPoint_> p;
  for (const auto& x : m.points) {
    p.push_back({x.offset_time, x.x, x.y, x.z, x.reflectivity, x.tag, x.line});
  }
  livox_ros_driver2_msg_dds__CustomMsg_ c{};
  c.header_ = to_c(m.header);
  c.timebase_ = m.timebase;
  c.point_num_ = m.point_num;
  c.lidar_id_ = m.lidar_id;
  std::copy(m.rsvd.begin(), m.rsvd.end(), c.rsvd_);
  c.points_._length = c.points_._maximum = static_cast<uint32_t>(p.size());
  c.points_._buffer = p.data();
  return cyclone_serialize(&c, livox_ros_driver2_msg_dds__CustomMsg__desc, e);
}

Bytes cyclone(const msg::VehicleOdometry& m, Endian e) {
  px4_msgs_msg_dds__VehicleOdometry_ c{};
  c.timestamp_ = m.timestamp;
  c.timestamp_sample_ = m.timestamp_sample;
  c.pose_frame_ = m.pose_frame;
  std::copy(m.position.begin(), m.position.end(), c.position_);
  std::copy(m.q.begin(), m.q.end(), c.q_);
  c.velocity_frame_ = m.velocity_frame;
  std::copy(m.velocity.begin(), m.velocity.end(), c.velocity_);
  std::copy(m.angular_velocity.begin(), m.angular_velocity.end(), c.angular_velocity_);
  std::copy(m.position_variance.begin(), m.position_variance.end(), c.position_variance_);
  std::copy(m.orientation_variance.begin(), m.orientation_variance.end(), c.orientation_variance_);
  std::copy(m.velocity_variance.begin(), m.velocity_variance.end(), c.velocity_variance_);
  c.reset_counter_ = m.reset_counter;
  c.quality_ = static_cast<char>(m.quality);
  return cyclone_serialize(&c, px4_msgs_msg_dds__VehicleOdometry__desc, e);
}

template <class T>
void expect_same_bytes(const T& m, const char* what) {
  for (Endian e : {Endian::kLittle, Endian::kBig}) {
    const Bytes theirs = cyclone(m, e);
    EXPECT_EQ(encode_cdr(m, e), theirs) << what << (e == Endian::kLittle ? " LE" : " BE");
    T back{};
    EXPECT_TRUE(decode_cdr(theirs, back).ok()) << what;
  }
}

TEST(CdrCycloneOracle, FixedSamplesMatch) {
  expect_same_bytes(test::make_sample<msg::Imu>(), "Imu");
  expect_same_bytes(test::make_sample<msg::Odometry>(), "Odometry");
  expect_same_bytes(test::make_sample<msg::PointCloud2>(), "PointCloud2");
  expect_same_bytes(test::make_sample<msg::CustomMsg>(), "CustomMsg");
  expect_same_bytes(test::make_sample<msg::VehicleOdometry>(), "VehicleOdometry");
}

TEST(CdrCycloneOracle, RandomMessagesMatch) {
  std::mt19937 rng(42);
  auto text = [&] {
    std::string s(rng() % 13, 'a');
    for (char& ch : s) ch = static_cast<char>('a' + rng() % 26);
    return s;
  };
  auto real = [&] { return std::uniform_real_distribution<double>(-1e3, 1e3)(rng); };
  for (int trial = 0; trial < 200; ++trial) {
    const msg::Header h{{static_cast<int32_t>(rng()), static_cast<uint32_t>(rng() % 1000000000)},
                        text()};
    msg::Odometry o;
    o.header = h;
    o.child_frame_id = text();
    o.pose.pose.position.x = real();
    o.twist.covariance[35] = real();
    expect_same_bytes(o, "Odometry");
    msg::Imu imu;
    imu.header = h;
    imu.linear_acceleration.z = real();
    expect_same_bytes(imu, "Imu");
    msg::CustomMsg c;
    c.header = h;
    c.timebase = (uint64_t{rng()} << 32) | rng();
    c.lidar_id = static_cast<uint8_t>(rng());
    const int n = static_cast<int>(rng() % 6);
    for (int i = 0; i < n; ++i) {
      c.points.push_back({static_cast<uint32_t>(rng()), float(real()), float(real()), float(real()),
                          static_cast<uint8_t>(rng()), static_cast<uint8_t>(rng()),
                          static_cast<uint8_t>(rng())});
    }
    c.point_num = static_cast<uint32_t>(n);
    expect_same_bytes(c, "CustomMsg");
    msg::PointCloud2 p;
    p.header = h;
    const int nf = static_cast<int>(rng() % 4);
    for (int i = 0; i < nf; ++i) {
      p.fields.push_back(
          {text(), static_cast<uint32_t>(rng() % 64), static_cast<uint8_t>(1 + rng() % 8), 1});
    }
    p.data.resize(rng() % 23);
    for (auto& b : p.data) b = static_cast<uint8_t>(rng());
    p.is_bigendian = rng() % 2;
    p.is_dense = rng() % 2;
    p.height = 1;
    p.width = static_cast<uint32_t>(p.data.size());
    p.point_step = 1;
    p.row_step = p.width;
    expect_same_bytes(p, "PointCloud2");
  }
}

}  // namespace
}  // namespace frlio::io::codec
