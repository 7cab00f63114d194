// gtest (no roscore) of the pipeline conversions: BeliefHandOff <-> BeliefArray round trip is
// exact; malformed messages are rejected with a message naming the field; camera info,
// images and clouds convert to the perception views.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "active_pose_estimation/nodes/belief_message.h"
#include "active_pose_estimation/nodes/conversions.h"
#include "active_pose_estimation/nodes/node_params.h"
#include "active_pose_estimation/nodes/sensor_decoding.h"
#include "active_pose_estimation/nodes/tf_helpers.h"

namespace {

ape::BeliefHandOff sampleHandOff() {
  ape::BeliefHandOff h;
  h.object = "L";
  h.grid.width = 7;
  h.grid.height = 5;
  h.grid.levels = 3;
  h.grid.cell_size_m = 0.025;
  h.map = ape::Grid2D(7, 5);
  for (int i = 0; i < h.map.size(); ++i) h.map[i] = static_cast<ape::CellValue>(i % 5);
  h.agent = {3, 4};
  for (int k = 0; k < 8; ++k) {
    ape::HandOffParticle p;
    p.weight = 0.1 / (k + 1) + 1e-17 * k;  // not representable in decimal: bits must survive
    p.pose.object = "L";
    p.pose.orientation = k;
    p.pose.anchor = {k % 7, (2 * k) % 5};
    h.particles.push_back(p);
  }
  return h;
}

std::string errorOf(const active_pose_estimation::BeliefArray& m) {
  try {
    ape_nodes::fromBeliefArray(m);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(BeliefConversions, RoundTripIsExact) {
  const ape::BeliefHandOff h = sampleHandOff();
  std_msgs::Header header;
  header.frame_id = "table";
  const auto msg = ape_nodes::toBeliefArray(h, header);
  EXPECT_EQ(msg.header.frame_id, "table");
  EXPECT_EQ(msg.map.size(), 35u);
  const ape::BeliefHandOff back = ape_nodes::fromBeliefArray(msg);
  EXPECT_EQ(back.object, h.object);
  EXPECT_EQ(back.grid.width, h.grid.width);
  EXPECT_EQ(back.grid.height, h.grid.height);
  EXPECT_EQ(back.grid.levels, h.grid.levels);
  EXPECT_EQ(back.grid.cell_size_m, h.grid.cell_size_m);
  EXPECT_EQ(back.map.data(), h.map.data());
  EXPECT_EQ(back.agent, h.agent);
  ASSERT_EQ(back.particles.size(), h.particles.size());
  for (size_t i = 0; i < h.particles.size(); ++i) {
    EXPECT_EQ(back.particles[i].weight, h.particles[i].weight);  // bit-exact
    EXPECT_EQ(back.particles[i].pose.object, "L");
    EXPECT_EQ(back.particles[i].pose.orientation, h.particles[i].pose.orientation);
    EXPECT_EQ(back.particles[i].pose.anchor, h.particles[i].pose.anchor);
  }
  // And back again: the same message.
  const auto again = ape_nodes::toBeliefArray(back, header);
  EXPECT_EQ(again.map, msg.map);
  ASSERT_EQ(again.particles.size(), msg.particles.size());
  for (size_t i = 0; i < msg.particles.size(); ++i)
    EXPECT_TRUE(again.particles[i] == msg.particles[i]);
}

TEST(BeliefConversions, MalformedMessagesAreRejected) {
  std_msgs::Header header;
  const auto good = ape_nodes::toBeliefArray(sampleHandOff(), header);
  EXPECT_EQ(errorOf(good), "");

  auto m = good;
  m.map.pop_back();
  EXPECT_NE(errorOf(m).find("map has 34 values"), std::string::npos) << errorOf(m);

  m = good;
  m.particles[2].orientation = 8;
  EXPECT_NE(errorOf(m).find("particles[2].orientation"), std::string::npos) << errorOf(m);

  m = good;
  m.particles[1].weight = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(errorOf(m).find("particles[1].weight"), std::string::npos) << errorOf(m);

  m = good;
  m.particles[0].weight = -1.0;
  EXPECT_NE(errorOf(m).find("particles[0].weight"), std::string::npos) << errorOf(m);

  m = good;
  m.particles.clear();
  EXPECT_NE(errorOf(m).find("no particles"), std::string::npos) << errorOf(m);

  m = good;
  for (auto& p : m.particles) p.weight = 0.0;
  EXPECT_NE(errorOf(m).find("sum to 0"), std::string::npos) << errorOf(m);

  m = good;
  m.map[3] = 5;
  EXPECT_NE(errorOf(m).find("map[3]"), std::string::npos) << errorOf(m);

  m = good;
  m.grid_width = 0;
  EXPECT_NE(errorOf(m).find("grid_width"), std::string::npos) << errorOf(m);

  m = good;
  m.cell_size_m = std::numeric_limits<double>::infinity();
  EXPECT_NE(errorOf(m).find("cell_size_m"), std::string::npos) << errorOf(m);

  m = good;  // beyond the widest margin a tilted camera may be over
  m.agent_x = static_cast<int>(good.grid_width) + ape::CameraCells::kMaxMargin;
  EXPECT_NE(errorOf(m).find("agent cell"), std::string::npos) << errorOf(m);
  m.agent_x = -ape::CameraCells::kMaxMargin - 1;
  EXPECT_NE(errorOf(m).find("agent cell"), std::string::npos) << errorOf(m);

  m = good;
  m.object.clear();
  EXPECT_NE(errorOf(m).find("object"), std::string::npos) << errorOf(m);
}

TEST(BeliefConversions, CameraInfoRoundTripsTheIntrinsics) {
  ape::Intrinsics K;
  K.width = 64;
  K.height = 48;
  K.fx = 120.0;
  K.fy = 121.0;
  K.cx = 32.0;
  K.cy = 24.0;
  const auto back = ape_nodes::intrinsicsFromCameraInfo(ape_nodes::toCameraInfo(K, {}));
  EXPECT_EQ(back.width, 64);
  EXPECT_EQ(back.height, 48);
  EXPECT_DOUBLE_EQ(back.fx, 120.0);
  EXPECT_DOUBLE_EQ(back.fy, 121.0);
  EXPECT_DOUBLE_EQ(back.cx, 32.0);
  EXPECT_DOUBLE_EQ(back.cy, 24.0);
  sensor_msgs::CameraInfo bad;
  EXPECT_THROW(ape_nodes::intrinsicsFromCameraInfo(bad), std::invalid_argument);
}

// Each broken field is refused with its name; nothing is clamped or replaced.
TEST(BeliefConversions, CameraInfoRefusesNonFiniteAndOutOfRangeFields) {
  ape::Intrinsics K;
  const sensor_msgs::CameraInfo good = ape_nodes::toCameraInfo(K, {});
  auto refused = [&](auto&& change, const std::string& field) {
    sensor_msgs::CameraInfo info = good;
    change(info);
    try {
      ape_nodes::intrinsicsFromCameraInfo(info);
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      return true;
    }
    return false;
  };
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(refused([&](auto& i) { i.K[0] = inf; }, "K[0]"));
  EXPECT_TRUE(refused([&](auto& i) { i.K[4] = -1.0; }, "K[4]"));
  EXPECT_TRUE(refused([&](auto& i) { i.K[2] = nan; }, "K[2]"));
  EXPECT_TRUE(refused([&](auto& i) { i.K[8] = inf; }, "K[8]"));
  EXPECT_TRUE(refused([&](auto& i) { i.K[2] = 64.0; }, "cx"));
  EXPECT_TRUE(refused([&](auto& i) { i.K[5] = -3.0; }, "cy"));
  EXPECT_TRUE(refused([&](auto& i) { i.width = 0x80000000u; }, "width"));
  EXPECT_TRUE(refused([&](auto& i) { i.height = ape_nodes::kMaxImageSidePx + 1; }, "height"));
  EXPECT_FALSE(refused([](auto&) {}, ""));
  EXPECT_FALSE(ape_nodes::hasDistortion(good));
  sensor_msgs::CameraInfo distorted = good;
  distorted.D = {0.1, 0.0, 0.0, 0.0, 0.0};
  EXPECT_TRUE(ape_nodes::hasDistortion(distorted));
}


TEST(BeliefConversions, ImagesRgbBgrAndWrongEncodings) {
  sensor_msgs::Image img;
  img.width = 2;
  img.height = 2;
  img.step = 8;  // padded rows
  img.encoding = "bgr8";
  img.data = {1, 2, 3, 4, 5, 6, 0, 0, 7, 8, 9, 10, 11, 12, 0, 0};
  const auto rgb = ape_nodes::packedRgb(img);
  const std::vector<uint8_t> want{3, 2, 1, 6, 5, 4, 9, 8, 7, 12, 11, 10};
  EXPECT_EQ(rgb, want);
  img.encoding = "rgb8";
  EXPECT_EQ(ape_nodes::packedRgb(img),
            (std::vector<uint8_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}));
  img.encoding = "mono8";
  EXPECT_THROW(ape_nodes::packedRgb(img), std::invalid_argument);
  img.encoding = "rgb8";
  img.data.resize(10);
  EXPECT_THROW(ape_nodes::packedRgb(img), std::invalid_argument);
}

TEST(BeliefConversions, CloudFromSimFormat) {
  ape::sim::RgbdFrame frame;
  frame.K.width = 2;
  frame.K.height = 1;
  frame.rgb.assign(6, 0);
  frame.depth = {0.2f, std::numeric_limits<float>::quiet_NaN()};
  frame.points = {Eigen::Vector3f(0.1f, -0.2f, 0.3f),
                  Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN())};
  frame.point_rgb = {0x00FF0010u, 0x00000000u};
  std_msgs::Header header;
  const auto cloud = ape_nodes::toPointCloud(frame, header);
  const auto arrays = ape_nodes::cloudArrays(cloud);
  ASSERT_EQ(arrays.points.size(), 2u);
  EXPECT_EQ(arrays.points[0], frame.points[0]);
  EXPECT_TRUE(std::isnan(arrays.points[1].x()));
  EXPECT_EQ(arrays.rgb[0], 0x00FF0010u);
  auto broken = cloud;
  broken.fields.pop_back();
  EXPECT_THROW(ape_nodes::cloudArrays(broken), std::invalid_argument);
  broken = cloud;
  broken.data.resize(5);
  EXPECT_THROW(ape_nodes::cloudArrays(broken), std::invalid_argument);
}

TEST(BeliefConversions, CameraCellAndMedian) {
  ape::GridSpec g;
  Eigen::Isometry3d pose = ape::cameraPoseOverCell(g, {3, 17}, ape::CameraSpec{});
  ape::Cell2 c;
  ASSERT_TRUE(ape_nodes::cameraCell(g, pose, &c));
  EXPECT_EQ(c, (ape::Cell2{3, 17}));
  pose.translation().x() = -0.01;  // beyond the edge: a tilted camera's cell
  ASSERT_TRUE(ape_nodes::cameraCell(g, pose, &c));
  EXPECT_EQ(c, (ape::Cell2{-1, 17}));
  pose.translation().x() = -(ape::CameraCells::kMaxMargin + 0.5) * g.cell_size_m;
  EXPECT_FALSE(ape_nodes::cameraCell(g, pose, &c));
  pose.translation().x() = std::nan("");
  EXPECT_FALSE(ape_nodes::cameraCell(g, pose, &c));
  EXPECT_DOUBLE_EQ(ape_nodes::median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(ape_nodes::median({4.0, 1.0, 2.0, 3.0}), 2.5);
  EXPECT_DOUBLE_EQ(ape_nodes::median({}), 0.0);
}

}  // namespace
