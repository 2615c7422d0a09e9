// Bounded list of BagIssue: readers report every problem, but memory stays bounded on hostile
// input.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "io/bag/bag_types.hpp"

namespace frlio::io::rosbag2 {

class IssueLog {
 public:
  static constexpr size_t kMaxIssues = 1000;

  void add(BagIssue issue) {
    if (issues_.size() < kMaxIssues) {
      issues_.push_back(std::move(issue));
    } else if (issues_.size() == kMaxIssues) {
      issues_.push_back(BagIssue{
          issue.file, 0, "",
          "more than " + std::to_string(kMaxIssues) + " issues; further ones are not recorded"});
    }
  }
  void add(const std::string& file, uint64_t offset, const std::string& topic,
           const std::string& problem) {
    add(BagIssue{file, offset, topic, problem});
  }
  [[nodiscard]] const std::vector<BagIssue>& issues() const { return issues_; }

 private:
  std::vector<BagIssue> issues_;
};

}  // namespace frlio::io::rosbag2
