// ROS message conversions (see ros_convert.hpp).
#include "arm_ros/ros_convert.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl_conversions/pcl_conversions.h>

namespace pushview::arm_ros {

namespace {

// An image message of `image`'s size with its header, encoding and row
// step set and room for the pixels.
sensor_msgs::Image image_msg_for(const cv::Mat& image, const char* encoding, int bytes_per_pixel,
                                 const std::string& frame, const ros::Time& stamp) {
  sensor_msgs::Image m;
  m.header.stamp = stamp;
  m.header.frame_id = frame;
  m.height = image.rows;
  m.width = image.cols;
  m.encoding = encoding;
  m.step = image.cols * bytes_per_pixel;
  m.data.resize(size_t(m.step) * m.height);
  return m;
}

}  // namespace

sensor_msgs::Image to_image_msg(const cv::Mat& bgr, const std::string& frame, const ros::Time& stamp) {
  sensor_msgs::Image m = image_msg_for(bgr, "bgr8", 3, frame, stamp);
  for (int r = 0; r < bgr.rows; ++r) std::memcpy(&m.data[size_t(r) * m.step], bgr.ptr(r), m.step);
  return m;
}

sensor_msgs::Image to_depth_msg(const cv::Mat& depth_m, const std::string& frame, const ros::Time& stamp) {
  // millimetres, as the RealSense driver publishes aligned depth
  sensor_msgs::Image m = image_msg_for(depth_m, "16UC1", 2, frame, stamp);
  for (int r = 0; r < depth_m.rows; ++r) {
    auto* out = reinterpret_cast<uint16_t*>(&m.data[size_t(r) * m.step]);
    const float* in = depth_m.ptr<float>(r);
    for (int c = 0; c < depth_m.cols; ++c)
      out[c] = std::isfinite(in[c]) && in[c] > 0 ? uint16_t(std::min(65535.0f, std::round(in[c] * 1000.0f))) : 0;
  }
  return m;
}

sensor_msgs::CameraInfo to_camera_info(const Intrinsics& K, const std::string& frame, const ros::Time& stamp) {
  sensor_msgs::CameraInfo m;
  m.header.stamp = stamp;
  m.header.frame_id = frame;
  m.width = K.width;
  m.height = K.height;
  m.distortion_model = "plumb_bob";
  m.D = {0, 0, 0, 0, 0};
  m.K = {K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1};
  m.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.P = {K.fx, 0, K.cx, 0, 0, K.fy, K.cy, 0, 0, 0, 1, 0};
  return m;
}

sensor_msgs::PointCloud2 to_cloud_msg(const Frame& f, const std::string& frame, const ros::Time& stamp) {
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  for (int v = 0; v < f.depth_m.rows; v += 2)
    for (int u = 0; u < f.depth_m.cols; u += 2) {
      const float z = f.depth_m.at<float>(v, u);
      if (!(z > 0) || !std::isfinite(z)) continue;
      const Eigen::Vector3d p = backproject(f.K, u, v, z);
      pcl::PointXYZRGB q;
      q.x = float(p.x()), q.y = float(p.y()), q.z = float(p.z());
      const cv::Vec3b c = f.bgr.at<cv::Vec3b>(v, u);
      q.b = c[0], q.g = c[1], q.r = c[2];
      cloud.push_back(q);
    }
  sensor_msgs::PointCloud2 m;
  pcl::toROSMsg(cloud, m);
  m.header.stamp = stamp;
  m.header.frame_id = frame;
  return m;
}

trajectory_msgs::JointTrajectory to_trajectory_msg(const arm::PushPlan& plan,
                                                   const std::array<std::string, arm::kJoints>& names,
                                                   const ros::Time& stamp) {
  trajectory_msgs::JointTrajectory m;
  m.header.stamp = stamp;
  m.joint_names.assign(names.begin(), names.end());
  for (const auto& p : plan.points) {
    trajectory_msgs::JointTrajectoryPoint tp;
    for (int j = 0; j < arm::kJoints; ++j) tp.positions.push_back(p.q[j]), tp.velocities.push_back(p.qd[j]);
    tp.time_from_start = ros::Duration(p.t_s);
    m.points.push_back(tp);
  }
  return m;
}

cv::Mat from_image_msg(const sensor_msgs::Image& msg) {
  if (msg.encoding != "bgr8" && msg.encoding != "rgb8")
    throw std::runtime_error("colour image encoding \"" + msg.encoding + "\" (expected bgr8 or rgb8)");
  if (msg.step < msg.width * 3 || msg.data.size() < size_t(msg.step) * msg.height)
    throw std::runtime_error("colour image smaller than its size says");
  cv::Mat out(int(msg.height), int(msg.width), CV_8UC3);
  for (int r = 0; r < out.rows; ++r) std::memcpy(out.ptr(r), &msg.data[size_t(r) * msg.step], size_t(msg.width) * 3);
  if (msg.encoding == "rgb8") cv::cvtColor(out, out, cv::COLOR_RGB2BGR);
  return out;
}

cv::Mat from_depth_msg(const sensor_msgs::Image& msg) {
  cv::Mat out(int(msg.height), int(msg.width), CV_32FC1);
  const bool mm = msg.encoding == "16UC1" || msg.encoding == "mono16";
  if (!mm && msg.encoding != "32FC1")
    throw std::runtime_error("depth image encoding \"" + msg.encoding + "\" (expected 16UC1 mm or 32FC1 m)");
  const size_t bpp = mm ? 2 : 4;
  if (msg.step < msg.width * bpp || msg.data.size() < size_t(msg.step) * msg.height)
    throw std::runtime_error("depth image smaller than its size says");
  for (int r = 0; r < out.rows; ++r) {
    float* o = out.ptr<float>(r);
    const uint8_t* row = &msg.data[size_t(r) * msg.step];
    for (int c = 0; c < out.cols; ++c) {
      if (mm) {
        uint16_t v;
        std::memcpy(&v, row + c * 2, 2);
        o[c] = v * 0.001f;
      } else {
        float v;
        std::memcpy(&v, row + c * 4, 4);
        o[c] = std::isfinite(v) && v > 0 ? v : 0.0f;
      }
    }
  }
  return out;
}

Intrinsics from_camera_info(const sensor_msgs::CameraInfo& msg) {
  Intrinsics K;
  K.width = int(msg.width);
  K.height = int(msg.height);
  K.fx = msg.K[0];
  K.fy = msg.K[4];
  K.cx = msg.K[2];
  K.cy = msg.K[5];
  return K;
}

}  // namespace pushview::arm_ros
