// The true world of a search episode, behind a small interface so that the headless
// experiment, the tests and (through ROS) the simulator can stand in for each other.
#pragma once

#include <string>

#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/search/search_model.h"

namespace ape {

class SearchWorld {
 public:
  virtual ~SearchWorld() = default;
  virtual Cell2 agentCell() const = 0;
  // Moves one cell; false (and *error set, nothing changed) when the move is refused.
  virtual bool move(int action, std::string* error) = 0;
  // What the camera sees from the current cell.
  virtual SearchObservation observe(ObservationKind kind) = 0;
};

// The `grid` world of ape_experiment: answers from the scene's ground truth through the
// per-cell error model (each observed cell reported as another observable class with
// probability cell_flip_probability; the binary bit flipped with the same probability).
class GridWorld : public SearchWorld {
 public:
  GridWorld(const Scene& scene, const ObjectLibrary& lib, const SearchOptions& options,
            uint64_t noise_seed);

  Cell2 agentCell() const override { return agent_; }
  bool move(int action, std::string* error) override;
  SearchObservation observe(ObservationKind kind) override;

  const Grid2D& truth() const { return truth_; }

 private:
  GridSpec grid_;
  CameraSpec camera_;
  ErrorModel error_;
  Grid2D truth_;
  Cell2 agent_;
  Rng rng_;
};

}  // namespace ape
