// libFuzzer target: an image from the wire to a grid observation, as the search node takes it
// (search_node_class.cpp): roscpp's deserialisation of a sensor_msgs/Image, packedRgb, then
// perception::gridObservation for the camera of the input's header (fuzz_view.h). Refused:
// std::invalid_argument (encoding, sizes, an image that does not match the intrinsics).
// Accepted observations must list cells of the camera's footprint, ascending, with a value
// perception reports. Anything else is a finding.
#include "fuzz_common.h"
#include "fuzz_view.h"

#include <sensor_msgs/Image.h>

#include <algorithm>

#include "active_pose_estimation/nodes/sensor_decoding.h"
#include "active_pose_estimation/perception/perception.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < ape_fuzz::kViewHeaderBytes) return 0;
  const ape::Configuration& config = ape_fuzz::configuration();
  const ape::GridSpec& grid = config.shared.grid;
  const ape_fuzz::FuzzView view = ape_fuzz::decodeView(data, grid, 32);
  sensor_msgs::Image msg;
  if (!ape_fuzz::deserialize<sensor_msgs::Image_>(data + ape_fuzz::kViewHeaderBytes,
                             size - ape_fuzz::kViewHeaderBytes, &msg))
    return 0;
  ape::SearchObservation obs;
  try {
    const std::vector<uint8_t> rgb = ape_nodes::packedRgb(msg);
    APE_FUZZ_CHECK(rgb.size() == static_cast<size_t>(msg.width) * msg.height * 3);
    const ape::perception::RgbImageView image{static_cast<int>(msg.width),
                                              static_cast<int>(msg.height), rgb.data()};
    obs = ape::perception::gridObservation(
        image, view.camera_pose, view.K, config.shared, config.perception,
        view.binary ? ape::ObservationKind::kBinary : ape::ObservationKind::kGrid);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  APE_FUZZ_CHECK(obs.cells.size() == obs.values.size());
  if (view.binary) APE_FUZZ_CHECK(obs.cells.empty());
  const std::vector<int> footprint = ape::visibleCells(grid, view.camera_pose, view.K);
  for (size_t i = 0; i < obs.cells.size(); ++i) {
    APE_FUZZ_CHECK(i == 0 || obs.cells[i - 1] < obs.cells[i]);
    APE_FUZZ_CHECK(std::binary_search(footprint.begin(), footprint.end(), obs.cells[i]));
    APE_FUZZ_CHECK(ape_fuzz::isReportedValue(obs.values[i]));
  }
  return 0;
}
