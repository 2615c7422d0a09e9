// Loopback participant on a random domain id, so parallel test processes do not cross-talk.
#pragma once

#include <random>

#include "dds/participant.hpp"

namespace frlio::dds::test {

inline ParticipantOptions loopback_options() {
  std::random_device rd;
  ParticipantOptions o;
  o.domain_id = 1 + rd() % 200;  // ROS 2 domains are 0..232 with the default port mapping
  o.localhost_only = true;
  return o;
}

}  // namespace frlio::dds::test
