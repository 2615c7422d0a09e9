#include "dds/topic_entities.hpp"

#include "dds/ros2_names.hpp"

namespace frlio::dds {

TopicEntity create_ros_topic(dds_entity_t participant, const std::string& ros_topic,
                             const std::string& ros_type) {
  TopicEntity out;
  out.type = find_type_support(ros_type);
  if (out.type == nullptr) {
    throw DdsError("dds: " + ros_topic + ": type " + ros_type + " is not supported");
  }
  const auto dds_name = ros_topic_to_dds(ros_topic);
  if (!dds_name) throw DdsError("dds: '" + ros_topic + "' is not a valid ROS 2 topic name");
  out.topic =
      dds_create_topic(participant, out.type->descriptor, dds_name->c_str(), nullptr, nullptr);
  if (out.topic < 0) {
    throw DdsError("dds: cannot create topic " + ros_topic + " (" + ros_type +
                   "): " + dds_strretcode(out.topic));
  }
  return out;
}

}  // namespace frlio::dds
