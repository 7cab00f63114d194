// The `grid` world of ape_experiment's search: what the camera would see of the scene's
// ground truth, without rendering colours or noise, then the error model on top. Each pixel's
// centre ray is cast against the scene's cubes and obstacle columns (exact box tests); the
// pixel is the target's, another object's or the table's by the first box it meets, and it
// counts in the cell where its ray meets the table plane, as perception counts it
// (perception/perception.h, core/view_raster.h): tall objects are seen beyond their
// footprint and hide what stands behind them. Every reported cell is then reported as
// another class with probability cell_flip_probability (the binary bit flipped likewise).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/core/shared_options.h"
#include "active_pose_estimation/pomcp/episode.h"

namespace ape {

class GridWorld : public pomcp::EpisodeWorld<SearchObservation> {
 public:
  // Observations of `kind` with shared's camera, cell decisions and error model; `shared`
  // must outlive the world and hold the scene's grid (else std::invalid_argument).
  GridWorld(const Scene& scene, const ObjectLibrary& lib, const SharedOptions& shared,
            ObservationKind kind, uint64_t noise_seed);
  GridWorld(const Scene&, const ObjectLibrary&, SharedOptions&&, ObservationKind,
            uint64_t) = delete;  // the world keeps a reference

  Cell2 agentCell() const override { return agent_; }
  // The camera was moved by someone else (the pose phase, before the search goes on).
  void setAgentCell(Cell2 cell) { agent_ = cell; }
  bool move(int action, std::string* error) override;
  SearchObservation observe() override;
  // The noiseless observation from `agent` (the camera over it).
  SearchObservation exact(Cell2 agent) const;

  const Grid2D& truth() const { return truth_; }

 private:
  struct Box {  // a cube or an obstacle's column, turned by yaw_rad about the vertical
    Eigen::Vector3d centre, half;
    double yaw_rad;
    CellValue value;  // kObject (the target) or kOtherObject (a distractor or an obstacle)
  };

  const SharedOptions& shared_;
  const GridSpec& grid_;
  CameraCells cameras_;  // where the camera may go
  ObservationKind kind_;
  Grid2D truth_;
  std::vector<Box> boxes_;
  Cell2 agent_;
  Rng rng_;
};

}  // namespace ape
