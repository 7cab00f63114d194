// Unit tests (no roscore) of the ROS layer's message conversions.
#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>
#include <tf2_eigen/tf2_eigen.h>

#include "active_pose_estimation/nodes/conversions.h"

namespace ape_nodes {
namespace {

// A 3 x 2 frame: pixel 4 (u = 1, v = 1) is a miss.
ape::sim::RgbdFrame smallFrame() {
  ape::sim::RgbdFrame f;
  f.K.width = 3;
  f.K.height = 2;
  const int n = 6;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int p = 0; p < n; ++p) {
    f.rgb.insert(f.rgb.end(), {uint8_t(10 * p), uint8_t(10 * p + 1), uint8_t(10 * p + 2)});
    f.depth.push_back(p == 4 ? nan : 0.1f * (p + 1));
    f.points.push_back(p == 4 ? Eigen::Vector3f::Constant(nan)
                              : Eigen::Vector3f(0.01f * p, -0.02f * p, 0.1f * (p + 1)));
    f.point_rgb.push_back(p == 4 ? 0u : (uint32_t(10 * p) << 16) | (uint32_t(10 * p + 1) << 8) |
                                            uint32_t(10 * p + 2));
  }
  return f;
}

std_msgs::Header header() {
  std_msgs::Header h;
  h.frame_id = "camera_optical_frame";
  h.stamp = ros::Time(12, 345);
  return h;
}

TEST(Conversions, RgbImage) {
  const auto f = smallFrame();
  const sensor_msgs::Image img = toRgbImage(f, header());
  EXPECT_EQ(img.encoding, "rgb8");
  EXPECT_EQ(img.width, 3u);
  EXPECT_EQ(img.height, 2u);
  EXPECT_EQ(img.step, 9u);
  EXPECT_EQ(img.header.frame_id, "camera_optical_frame");
  EXPECT_EQ(img.header.stamp, ros::Time(12, 345));
  EXPECT_EQ(img.data, f.rgb);
}

TEST(Conversions, DepthImageKeepsNaN) {
  const auto f = smallFrame();
  const sensor_msgs::Image img = toDepthImage(f, header());
  EXPECT_EQ(img.encoding, "32FC1");
  EXPECT_EQ(img.step, 12u);
  ASSERT_EQ(img.data.size(), 6 * sizeof(float));
  float d[6];
  std::memcpy(d, img.data.data(), sizeof(d));
  for (int p = 0; p < 6; ++p) {
    if (p == 4)
      EXPECT_TRUE(std::isnan(d[p]));
    else
      EXPECT_FLOAT_EQ(d[p], 0.1f * (p + 1));
  }
}

TEST(Conversions, PointCloudLayout) {
  const auto f = smallFrame();
  const sensor_msgs::PointCloud2 c = toPointCloud(f, header());
  EXPECT_EQ(c.width, 3u);
  EXPECT_EQ(c.height, 2u);
  EXPECT_FALSE(c.is_dense);
  EXPECT_EQ(c.point_step, 16u);
  EXPECT_EQ(c.row_step, 48u);
  ASSERT_EQ(c.fields.size(), 4u);
  const char* names[] = {"x", "y", "z", "rgb"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(c.fields[i].name, names[i]);
    EXPECT_EQ(c.fields[i].offset, 4u * i);
    EXPECT_EQ(c.fields[i].datatype, sensor_msgs::PointField::FLOAT32);
    EXPECT_EQ(c.fields[i].count, 1u);
  }
  ASSERT_EQ(c.data.size(), 6u * 16u);
  for (int p = 0; p < 6; ++p) {
    float xyz[3];
    uint32_t rgb;
    std::memcpy(xyz, &c.data[16 * p], 12);
    std::memcpy(&rgb, &c.data[16 * p + 12], 4);
    if (p == 4) {
      EXPECT_TRUE(std::isnan(xyz[0]) && std::isnan(xyz[1]) && std::isnan(xyz[2]));
    } else {
      EXPECT_FLOAT_EQ(xyz[0], 0.01f * p);
      EXPECT_FLOAT_EQ(xyz[1], -0.02f * p);
      EXPECT_FLOAT_EQ(xyz[2], 0.1f * (p + 1));
    }
    EXPECT_EQ(rgb, f.point_rgb[p]);
  }
}

TEST(Conversions, InconsistentFrameIsRefused) {
  auto f = smallFrame();
  f.depth.pop_back();
  EXPECT_THROW(toDepthImage(f, header()), std::invalid_argument);
  EXPECT_NO_THROW(toRgbImage(f, header()));
  f = smallFrame();
  f.rgb.clear();
  EXPECT_THROW(toRgbImage(f, header()), std::invalid_argument);
  f = smallFrame();
  f.point_rgb.resize(2);
  EXPECT_THROW(toPointCloud(f, header()), std::invalid_argument);
}

TEST(Conversions, CameraInfoUsesPixelCentres) {
  ape::Intrinsics K;  // 64 x 64, fx = fy = 128, cx = cy = 32 (pixel corners)
  const sensor_msgs::CameraInfo info = toCameraInfo(K, header());
  EXPECT_EQ(info.width, 64u);
  EXPECT_EQ(info.height, 64u);
  EXPECT_DOUBLE_EQ(info.K[0], 128.0);
  EXPECT_DOUBLE_EQ(info.K[2], 31.5);
  EXPECT_DOUBLE_EQ(info.K[4], 128.0);
  EXPECT_DOUBLE_EQ(info.K[5], 31.5);
  EXPECT_DOUBLE_EQ(info.P[2], 31.5);
  EXPECT_DOUBLE_EQ(info.P[10], 1.0);
  EXPECT_EQ(info.D.size(), 5u);
}

TEST(Conversions, JointStateAndTransform) {
  std::array<std::string, 7> names;
  ape::sim::Joints q;
  for (int i = 0; i < 7; ++i) {
    names[i] = "panda_joint" + std::to_string(i + 1);
    q[i] = 0.1 * i;
  }
  const auto js = toJointState(names, q, ros::Time(5, 0));
  ASSERT_EQ(js.name.size(), 7u);
  ASSERT_EQ(js.position.size(), 7u);
  EXPECT_EQ(js.name[6], "panda_joint7");
  EXPECT_DOUBLE_EQ(js.position[3], 0.3);
  EXPECT_EQ(js.header.stamp, ros::Time(5, 0));

  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.2, -0.35, 0.0);
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const auto t = toTransform(T, "table", "panda_link0", ros::Time(1, 0));
  EXPECT_EQ(t.header.frame_id, "table");
  EXPECT_EQ(t.child_frame_id, "panda_link0");
  EXPECT_TRUE(tf2::transformToEigen(t).isApprox(T, 1e-12));
}

TEST(Conversions, WorldMarkers) {
  ape::sim::WorldDescription w;
  w.boxes.push_back(ape::sim::cellCube(ape::GridSpec{}, ape::Cell3{1, 2, 0}, Eigen::Vector3f(1, 0, 0), 1));
  w.boxes.push_back(ape::sim::cellCube(ape::GridSpec{}, ape::Cell3{5, 5, 0}, Eigen::Vector3f(0, 0, 1), 2));
  std_msgs::Header h;
  h.frame_id = "table";
  const auto array = worldMarkers(w, h);
  ASSERT_EQ(array.markers.size(), 4u);  // DELETEALL, table, 2 cubes
  EXPECT_EQ(array.markers[0].action, visualization_msgs::Marker::DELETEALL);
  EXPECT_EQ(array.markers[1].ns, "table");
  EXPECT_NEAR(array.markers[1].pose.position.z, -0.025, 1e-12);
  EXPECT_EQ(array.markers[2].ns, "target");
  EXPECT_NEAR(array.markers[2].pose.position.x, 0.03, 1e-12);
  EXPECT_NEAR(array.markers[2].pose.position.y, 0.05, 1e-12);
  EXPECT_FLOAT_EQ(array.markers[2].color.r, 1.0f);
  EXPECT_EQ(array.markers[3].ns, "distractor");
  for (const auto& m : array.markers) EXPECT_EQ(m.header.frame_id, "table");
}

}  // namespace
}  // namespace ape_nodes
