#include "dds/ros2_names.hpp"

#include <algorithm>

#include "dds/type_support.hpp"

namespace frlio::dds {
namespace {

constexpr std::string_view kTopicPrefix = "rt/";
constexpr std::string_view kDdsModule = "::msg::dds_::";

bool is_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '/';
}

bool is_identifier(std::string_view s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return c != '/' && is_name_char(c); });
}

}  // namespace

std::optional<std::string> ros_topic_to_dds(std::string_view ros_topic) {
  if (!ros_topic.empty() && ros_topic.front() == '/') ros_topic.remove_prefix(1);
  if (ros_topic.empty() || ros_topic.back() == '/') return std::nullopt;
  if (ros_topic.find("//") != std::string_view::npos) return std::nullopt;
  if (!std::all_of(ros_topic.begin(), ros_topic.end(), is_name_char)) return std::nullopt;
  if (ros_topic.front() >= '0' && ros_topic.front() <= '9') return std::nullopt;
  return std::string(kTopicPrefix) + std::string(ros_topic);
}

std::optional<std::string> dds_topic_to_ros(std::string_view dds_topic) {
  if (!dds_topic.starts_with(kTopicPrefix) || dds_topic.size() == kTopicPrefix.size()) {
    return std::nullopt;
  }
  std::string out(1, '/');  // (append, not operator+: avoids a GCC 12 -Wrestrict false positive)
  out.append(dds_topic.substr(kTopicPrefix.size()));
  return out;
}

std::optional<std::string> ros_type_to_dds(std::string_view ros_type) {
  const auto first = ros_type.find('/');
  if (first == std::string_view::npos) return std::nullopt;
  const auto second = ros_type.find('/', first + 1);
  if (second == std::string_view::npos) return std::nullopt;
  const std::string_view pkg = ros_type.substr(0, first);
  const std::string_view mid = ros_type.substr(first + 1, second - first - 1);
  const std::string_view name = ros_type.substr(second + 1);
  if (mid != "msg" || !is_identifier(pkg) || !is_identifier(name)) return std::nullopt;
  return std::string(pkg) + std::string(kDdsModule) + std::string(name) + "_";
}

std::optional<std::string> dds_type_to_ros(std::string_view dds_type) {
  const auto pos = dds_type.find(kDdsModule);
  if (pos == std::string_view::npos) return std::nullopt;
  const std::string_view pkg = dds_type.substr(0, pos);
  std::string_view name = dds_type.substr(pos + kDdsModule.size());
  if (!name.ends_with('_')) return std::nullopt;
  name.remove_suffix(1);
  if (!is_identifier(pkg) || !is_identifier(name)) return std::nullopt;
  return std::string(pkg) + "/msg/" + std::string(name);
}

std::vector<std::string> supported_ros_types() {
  std::vector<std::string> out;
  for (const TypeSupport& t : all_type_supports()) out.emplace_back(t.ros_type);
  std::sort(out.begin(), out.end());
  return out;
}

bool is_supported_ros_type(std::string_view ros_type) {
  return find_type_support(ros_type) != nullptr;
}

}  // namespace frlio::dds
