// Conversions of flight outputs to ROS 2 message structs.
#include "output/ros_messages.hpp"

#include "io/codec/point_cloud2_access.hpp"

namespace frlio::output {

namespace {
io::msg::Header header(int64_t t_ns, const std::string& frame) {
  return io::msg::Header{io::msg::Time::from_ns(t_ns), frame};
}
io::msg::Quaternion quaternion(const Eigen::Quaterniond& q) {
  return {q.x(), q.y(), q.z(), q.w()};
}
io::msg::Vector3 vector3(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
void copy_row_major(const Eigen::Matrix<double, 6, 6>& m, std::array<double, 36>& out) {
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) out[r * 6 + c] = m(r, c);
}
}  // namespace

io::msg::Odometry to_odometry(const flight::FlightOutput& out, const FrameNames& frames) {
  io::msg::Odometry odom;
  odom.header = header(out.t_ns, frames.odom);
  odom.child_frame_id = frames.body;
  odom.pose.pose.position = {out.p_w_i.x(), out.p_w_i.y(), out.p_w_i.z()};
  odom.pose.pose.orientation = quaternion(out.q_w_i);
  copy_row_major(out.pose_covariance, odom.pose.covariance);
  odom.twist.twist.linear = vector3(out.v_i);
  odom.twist.twist.angular = vector3(out.omega_i);
  copy_row_major(out.twist_covariance, odom.twist.covariance);
  return odom;
}

io::msg::TFMessage to_tf(const flight::FlightOutput& out, const FrameNames& frames) {
  io::msg::TransformStamped tf;
  tf.header = header(out.t_ns, frames.odom);
  tf.child_frame_id = frames.body;
  tf.transform.translation = vector3(out.p_w_i);
  tf.transform.rotation = quaternion(out.q_w_i);  // the same pose as /odom (consistent TF)
  return io::msg::TFMessage{{tf}};
}

io::msg::Path to_path(std::span<const runtime::PathPose> poses, const FrameNames& frames) {
  io::msg::Path path;
  if (poses.empty()) return path;
  path.header = header(poses.back().t_ns, frames.odom);
  path.poses.reserve(poses.size());
  for (const runtime::PathPose& p : poses) {
    io::msg::PoseStamped ps;
    ps.header = header(p.t_ns, frames.odom);
    ps.pose.position = {p.p_w_i.x(), p.p_w_i.y(), p.p_w_i.z()};
    ps.pose.orientation = quaternion(p.q_w_i);
    path.poses.push_back(std::move(ps));
  }
  return path;
}

io::msg::PointCloud2 to_cloud(std::span<const Eigen::Vector3f> points_w, int64_t t_ns,
                              const FrameNames& frames) {
  std::vector<io::codec::XyziPoint> xyzi;
  xyzi.reserve(points_w.size());
  for (const Eigen::Vector3f& p : points_w) xyzi.push_back({p.x(), p.y(), p.z(), 0.0f});
  return io::codec::build_point_cloud2(header(t_ns, frames.odom), xyzi);
}

}  // namespace frlio::output
