// Bag inputs: nav_msgs/Odometry, geometry_msgs/PoseStamped and nav_msgs/Path topics of any bag
// format open_bag() reads, decoded with the CDR (ROS 2) or ROS 1 codecs.
#include <algorithm>
#include <stdexcept>

#include "eval/inputs.hpp"
#include "io/bag/bag_reader.hpp"
#include "io/codec/cdr.hpp"
#include "io/codec/ros1.hpp"
#include "io/msg/odometry.hpp"

namespace frlio::eval {
namespace {

enum class PoseTopicKind { kOdometry, kPoseStamped, kPath, kOther };

PoseTopicKind kind_of(const std::string& type) {
  if (type == "nav_msgs/msg/Odometry" || type == "nav_msgs/Odometry")
    return PoseTopicKind::kOdometry;
  if (type == "geometry_msgs/msg/PoseStamped" || type == "geometry_msgs/PoseStamped") {
    return PoseTopicKind::kPoseStamped;
  }
  if (type == "nav_msgs/msg/Path" || type == "nav_msgs/Path") return PoseTopicKind::kPath;
  return PoseTopicKind::kOther;
}

template <typename T>
io::codec::DecodeResult decode(const io::BagMessageView& m, T& out) {
  if (m.topic->serialization_format == "ros1") return io::codec::decode_ros1(m.data, out);
  return io::codec::decode_cdr(m.data, out);
}

PoseSample to_sample(const io::msg::Header& header, const io::msg::Pose& pose) {
  PoseSample s;
  s.t_ns = header.stamp.to_ns();
  s.p_w_b = {pose.position.x, pose.position.y, pose.position.z};
  const auto& q = pose.orientation;
  s.q_w_b = Eigen::Quaterniond(q.w, q.x, q.y, q.z);
  return s;
}

bool usable(const PoseSample& s) {
  return s.p_w_b.allFinite() && s.q_w_b.coeffs().allFinite() && s.q_w_b.norm() > 1e-9;
}

// Picks the topic: the named one, or the only pose-like one (preferring `preferred`).
const io::TopicInfo& pick_topic(const io::BagReader& reader, const std::string& path,
                                const std::string& topic, PoseTopicKind preferred) {
  std::string candidates;
  const io::TopicInfo* only = nullptr;
  int count = 0, preferred_count = 0;
  const io::TopicInfo* only_preferred = nullptr;
  for (const auto& t : reader.topics()) {
    const PoseTopicKind k = kind_of(t.type);
    if (!topic.empty()) {
      if (t.name != topic) continue;
      if (k == PoseTopicKind::kOther) {
        throw std::runtime_error(
            path + ": topic " + topic + " has type " + t.type +
            " (need nav_msgs/Odometry, geometry_msgs/PoseStamped or nav_msgs/Path)");
      }
      return t;
    }
    if (k == PoseTopicKind::kOther) continue;
    candidates += (candidates.empty() ? "" : ", ") + t.name + " [" + t.type + "]";
    ++count;
    only = &t;
    if (k == preferred) {
      ++preferred_count;
      only_preferred = &t;
    }
  }
  if (!topic.empty()) throw std::runtime_error(path + ": no topic " + topic + " in the bag");
  if (preferred_count == 1) return *only_preferred;
  if (count == 1) return *only;
  if (count == 0) {
    throw std::runtime_error(path + ": no Odometry, PoseStamped or Path topic in the bag");
  }
  throw std::runtime_error(path +
                           ": several pose topics, pick one with a topic option: " + candidates);
}

struct BagPoses {
  std::vector<PoseSample> poses;           // sorted, unique stamps
  std::vector<VelocitySample> velocity;    // Odometry twist.linear (body frame)
  std::vector<int64_t> header_stamps_ns;   // arrival order
  std::vector<int64_t> receive_stamps_ns;  // bag log times, arrival order
  std::vector<std::string> warnings;
  std::string topic;
};

BagPoses read_bag_poses(const std::string& path, const std::string& topic,
                        PoseTopicKind preferred) {
  const auto reader = io::open_bag(path);
  const io::TopicInfo& info = pick_topic(*reader, path, topic, preferred);
  BagPoses out;
  out.topic = info.name;
  const PoseTopicKind kind = kind_of(info.type);
  reader->set_topic_filter({info.name});
  io::BagMessageView m;
  size_t bad = 0, unusable = 0;
  std::string first_problem;
  std::vector<PoseSample> last_path;
  while (reader->next(m)) {
    io::codec::DecodeResult result;
    if (kind == PoseTopicKind::kOdometry) {
      io::msg::Odometry odom;
      result = decode(m, odom);
      if (result.ok()) {
        const PoseSample s = to_sample(odom.header, odom.pose.pose);
        if (!usable(s)) {
          ++unusable;
          continue;
        }
        out.poses.push_back(s);
        const auto& v = odom.twist.twist.linear;
        out.velocity.push_back({s.t_ns, Eigen::Vector3d(v.x, v.y, v.z)});
        out.header_stamps_ns.push_back(s.t_ns);
        out.receive_stamps_ns.push_back(m.log_time_ns);
      }
    } else if (kind == PoseTopicKind::kPoseStamped) {
      io::msg::PoseStamped pose;
      result = decode(m, pose);
      if (result.ok()) {
        const PoseSample s = to_sample(pose.header, pose.pose);
        if (!usable(s)) {
          ++unusable;
          continue;
        }
        out.poses.push_back(s);
        out.header_stamps_ns.push_back(s.t_ns);
        out.receive_stamps_ns.push_back(m.log_time_ns);
      }
    } else {
      io::msg::Path p;
      result = decode(m, p);
      if (result.ok()) {
        // A Path carries the whole trajectory so far: keep the last one's poses.
        last_path.clear();
        for (const auto& ps : p.poses) {
          const PoseSample s = to_sample(ps.header, ps.pose);
          if (usable(s)) last_path.push_back(s);
        }
        out.header_stamps_ns.push_back(p.header.stamp.to_ns());
        out.receive_stamps_ns.push_back(m.log_time_ns);
      }
    }
    if (!result.ok()) {
      if (bad++ == 0) first_problem = result.message();
    }
  }
  if (kind == PoseTopicKind::kPath) out.poses = std::move(last_path);
  for (auto& s : out.poses) s.q_w_b.normalize();
  if (bad > 0) {
    out.warnings.push_back(path + " " + info.name + ": " + std::to_string(bad) +
                           " messages failed to decode (first: " + first_problem + ")");
  }
  if (unusable > 0) {
    out.warnings.push_back(path + " " + info.name + ": " + std::to_string(unusable) +
                           " poses with non-finite values or zero quaternion skipped");
  }
  for (const auto& issue : reader->issues()) {
    out.warnings.push_back(issue.file + " @" + std::to_string(issue.offset) + ": " + issue.problem);
    if (out.warnings.size() > 20) break;
  }
  // Sort by stamp (stable: arrival order among equals) and drop repeated stamps.
  std::vector<size_t> order(out.poses.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return out.poses[a].t_ns < out.poses[b].t_ns; });
  std::vector<PoseSample> poses;
  std::vector<VelocitySample> velocity;
  size_t repeated = 0;
  for (size_t k : order) {
    if (!poses.empty() && out.poses[k].t_ns == poses.back().t_ns) {
      ++repeated;
      continue;
    }
    poses.push_back(out.poses[k]);
    if (!out.velocity.empty()) velocity.push_back(out.velocity[k]);
  }
  if (repeated > 0) {
    out.warnings.push_back(path + " " + info.name + ": " + std::to_string(repeated) +
                           " poses with a repeated stamp dropped");
  }
  out.poses = std::move(poses);
  out.velocity = std::move(velocity);
  if (out.poses.empty())
    throw std::runtime_error(path + ": topic " + info.name + " holds no usable poses");
  return out;
}

}  // namespace

Estimate load_estimate_from_bag(const EstimateSource& source) {
  BagPoses b = read_bag_poses(source.path, source.topic, PoseTopicKind::kOdometry);
  const bool empty_twist = std::all_of(b.velocity.begin(), b.velocity.end(),
                                       [](const VelocitySample& v) { return v.v_b.isZero(0.0); });
  if (!b.velocity.empty() && empty_twist) {
    b.warnings.push_back(source.path + " " + b.topic +
                         ": every twist is zero (baseline output without velocity): velocity "
                         "metrics skipped");
    b.velocity.clear();
  }
  Estimate est;
  est.poses = std::move(b.poses);
  est.velocity = std::move(b.velocity);
  est.header_stamps_ns = std::move(b.header_stamps_ns);
  est.receive_stamps_ns = std::move(b.receive_stamps_ns);
  est.warnings = std::move(b.warnings);
  return est;
}

std::vector<PoseSample> load_poses_from_bag(const std::string& path, const std::string& topic) {
  return read_bag_poses(path, topic, PoseTopicKind::kPoseStamped).poses;
}

bool bag_inputs_supported() {
  return true;
}

}  // namespace frlio::eval
