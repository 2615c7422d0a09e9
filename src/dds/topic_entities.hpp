// Internal: creating the DDS topic of a ROS 2 topic name and type. frlio_dds .cpp files only.
#pragma once

#include <string>

#include <dds/dds.h>

#include "dds/type_support.hpp"

namespace frlio::dds {

struct TopicEntity {
  dds_entity_t topic = 0;
  const TypeSupport* type = nullptr;
};

/// Finds the type and creates (or re-uses) the topic "rt/..." in `participant`. Throws DdsError
/// naming the topic for an unsupported type, a bad name or a type clash.
TopicEntity create_ros_topic(dds_entity_t participant, const std::string& ros_topic,
                             const std::string& ros_type);

}  // namespace frlio::dds
