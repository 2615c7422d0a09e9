// Loopback participant on a domain id of its own, so parallel test processes do not cross-talk:
// a random start, then the first domain 1..200 whose lock file this process can flock. The lock
// (fd kept open, close-on-exec) is held until the process exits; every call takes a new domain.
// Cross-process and cross-build-dir: all fr-lio DDS tests on the machine share /tmp.
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <random>
#include <string>

#include "dds/participant.hpp"

namespace frlio::dds::test {

inline ParticipantOptions loopback_options() {
  constexpr uint32_t kDomains = 200;  // ROS 2 domains are 0..232 with the default port mapping
  std::random_device rd;
  ParticipantOptions o;
  o.localhost_only = true;
  const uint32_t first = rd() % kDomains;
  o.domain_id = 1 + first;  // fallback if /tmp is unusable: random, as before
  for (uint32_t k = 0; k < kDomains; ++k) {
    const uint32_t domain = 1 + (first + k) % kDomains;
    const std::string path = "/tmp/frlio_dds_domain_" + std::to_string(domain) + ".lock";
    const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) break;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) {
      o.domain_id = domain;  // fd stays open: the claim lasts until this process exits
      return o;
    }
    close(fd);
  }
  return o;
}

}  // namespace frlio::dds::test
