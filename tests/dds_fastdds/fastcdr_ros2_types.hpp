// The Fast DDS side of the cross-vendor tests: ROS 2 Imu and Odometry serialized field by field
// with eProsima Fast CDR (XCDR1, as rmw_fastrtps does), independent of fr-lio's own CDR codec, and
// a Fast DDS TopicDataType carrying the exact ROS 2 type name. io::msg structs only hold the
// values.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include "io/msg/imu.hpp"
#include "io/msg/odometry.hpp"

namespace frlio::fastdds_test {

using eprosima::fastcdr::Cdr;

// builtin_interfaces/Time, std_msgs/Header, geometry_msgs/{Point,Vector3,Quaternion}
inline void write(Cdr& c, const io::msg::Header& h) {
  c << h.stamp.sec << h.stamp.nanosec << h.frame_id;
}
inline void read(Cdr& c, io::msg::Header& h) {
  c >> h.stamp.sec >> h.stamp.nanosec >> h.frame_id;
}
template <class Xyz>
void write_xyz(Cdr& c, const Xyz& v) {
  c << v.x << v.y << v.z;
}
template <class Xyz>
void read_xyz(Cdr& c, Xyz& v) {
  c >> v.x >> v.y >> v.z;
}
inline void write(Cdr& c, const io::msg::Quaternion& q) {
  c << q.x << q.y << q.z << q.w;
}
inline void read(Cdr& c, io::msg::Quaternion& q) {
  c >> q.x >> q.y >> q.z >> q.w;
}

// sensor_msgs/msg/Imu
inline void write(Cdr& c, const io::msg::Imu& m) {
  write(c, m.header);
  write(c, m.orientation);
  c << m.orientation_covariance;
  write_xyz(c, m.angular_velocity);
  c << m.angular_velocity_covariance;
  write_xyz(c, m.linear_acceleration);
  c << m.linear_acceleration_covariance;
}
inline void read(Cdr& c, io::msg::Imu& m) {
  read(c, m.header);
  read(c, m.orientation);
  c >> m.orientation_covariance;
  read_xyz(c, m.angular_velocity);
  c >> m.angular_velocity_covariance;
  read_xyz(c, m.linear_acceleration);
  c >> m.linear_acceleration_covariance;
}

// nav_msgs/msg/Odometry
inline void write(Cdr& c, const io::msg::Odometry& m) {
  write(c, m.header);
  c << m.child_frame_id;
  write_xyz(c, m.pose.pose.position);
  write(c, m.pose.pose.orientation);
  c << m.pose.covariance;
  write_xyz(c, m.twist.twist.linear);
  write_xyz(c, m.twist.twist.angular);
  c << m.twist.covariance;
}
inline void read(Cdr& c, io::msg::Odometry& m) {
  read(c, m.header);
  c >> m.child_frame_id;
  read_xyz(c, m.pose.pose.position);
  read(c, m.pose.pose.orientation);
  c >> m.pose.covariance;
  read_xyz(c, m.twist.twist.linear);
  read_xyz(c, m.twist.twist.angular);
  c >> m.twist.covariance;
}

/// Fast DDS type support for T under its ROS 2 DDS type name ("sensor_msgs::msg::dds_::Imu_"):
/// keyless, plain CDR with a 4-byte encapsulation header, no XTypes type information sent
/// (rmw_fastrtps does the same, so matching falls back to the type name).
template <class T>
class RosTopicType : public eprosima::fastdds::dds::TopicDataType {
 public:
  /// Generous bound for the test messages (an Odometry with short frame ids is ~720 bytes).
  static constexpr uint32_t kMaxSerializedBytes = 16 * 1024;

  explicit RosTopicType(const std::string& dds_type_name) {
    setName(dds_type_name.c_str());
    m_typeSize = kMaxSerializedBytes;
    m_isGetKeyDefined = false;
    auto_fill_type_object(false);
    auto_fill_type_information(false);
  }

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data), payload->max_size);
    Cdr cdr(buffer, Cdr::DEFAULT_ENDIAN, Cdr::DDS_CDR);
    payload->encapsulation = cdr.endianness() == Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
    try {
      cdr.serialize_encapsulation();
      write(cdr, *static_cast<const T*>(data));
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;  // does not fit the payload
    }
    payload->length = static_cast<uint32_t>(cdr.getSerializedDataLength());
    return true;
  }

  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data), payload->length);
    Cdr cdr(buffer, Cdr::DEFAULT_ENDIAN, Cdr::DDS_CDR);
    try {
      cdr.read_encapsulation();
      payload->encapsulation = cdr.endianness() == Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
      read(cdr, *static_cast<T*>(data));
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;  // truncated or malformed
    }
    return true;
  }

  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data]() -> uint32_t {
      std::vector<char> scratch(kMaxSerializedBytes);
      eprosima::fastcdr::FastBuffer buffer(scratch.data(), scratch.size());
      Cdr cdr(buffer, Cdr::DEFAULT_ENDIAN, Cdr::DDS_CDR);
      try {
        cdr.serialize_encapsulation();
        write(cdr, *static_cast<const T*>(data));
      } catch (const eprosima::fastcdr::exception::Exception&) {
        return kMaxSerializedBytes;
      }
      return static_cast<uint32_t>(cdr.getSerializedDataLength());
    };
  }

  void* createData() override { return new T(); }
  void deleteData(void* data) override { delete static_cast<T*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

}  // namespace frlio::fastdds_test
