// libFuzzer target: a point cloud from the wire to a voxel observation, as the pose
// estimation node takes it (pose_estimation_node_class.cpp, onCloud): roscpp's
// deserialisation of a sensor_msgs/PointCloud2, cloudArrays, then perception::voxelObservation
// and perception::targetPoints for the camera of the input's header (fuzz_view.h). Refused:
// std::invalid_argument (fields, sizes). Accepted observations must list voxels of the grid,
// ascending, each object, other_object or empty; target points must be finite. Anything else
// is a finding.
#include "fuzz_common.h"
#include "fuzz_view.h"

#include <sensor_msgs/PointCloud2.h>

#include "active_pose_estimation/nodes/sensor_decoding.h"
#include "active_pose_estimation/perception/perception.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < ape_fuzz::kViewHeaderBytes) return 0;
  const ape::Configuration& config = ape_fuzz::configuration();
  const ape::GridSpec& grid = config.shared.grid;
  const ape_fuzz::FuzzView view = ape_fuzz::decodeView(data, grid, 24);
  sensor_msgs::PointCloud2 msg;
  if (!ape_fuzz::deserialize<sensor_msgs::PointCloud2_>(data + ape_fuzz::kViewHeaderBytes,
                             size - ape_fuzz::kViewHeaderBytes, &msg))
    return 0;
  ape::PoseObservation obs;
  std::vector<Eigen::Vector3d> target;
  try {
    const ape_nodes::CloudArrays arrays = ape_nodes::cloudArrays(msg);
    APE_FUZZ_CHECK(arrays.points.size() == arrays.rgb.size());
    APE_FUZZ_CHECK(arrays.points.size() == static_cast<size_t>(msg.width) * msg.height);
    const ape::perception::CloudView cloud{arrays.points.data(), arrays.rgb.data(),
                                           arrays.points.size()};
    obs = ape::perception::voxelObservation(cloud, view.camera_pose, view.K, config.shared,
                                            config.perception);
    target = ape::perception::targetPoints(cloud, view.camera_pose, view.K, config.perception);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  APE_FUZZ_CHECK(obs.voxels.size() == obs.values.size());
  for (size_t i = 0; i < obs.voxels.size(); ++i) {
    APE_FUZZ_CHECK(i == 0 || obs.voxels[i - 1] < obs.voxels[i]);
    APE_FUZZ_CHECK(obs.voxels[i] >= 0 && obs.voxels[i] < grid.numVoxels());
    APE_FUZZ_CHECK(ape_fuzz::isReportedValue(obs.values[i]));
  }
  for (const Eigen::Vector3d& p : target) APE_FUZZ_CHECK(p.allFinite());
  return 0;
}
