// The `grid` world of ape_experiment's search: answers from the scene's ground truth through
// the error model (each observed cell reported as another observable class with probability
// cell_flip_probability; the binary bit flipped with the same probability).
#pragma once

#include <string>

#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/pomcp/episode.h"
#include "active_pose_estimation/search/search_options.h"

namespace ape {

class GridWorld : public pomcp::EpisodeWorld<SearchObservation> {
 public:
  // Observations of options.observation's kind.
  GridWorld(const Scene& scene, const ObjectLibrary& lib, const SearchOptions& options,
            uint64_t noise_seed);

  Cell2 agentCell() const override { return agent_; }
  bool move(int action, std::string* error) override;
  SearchObservation observe() override;

  const Grid2D& truth() const { return truth_; }

 private:
  GridSpec grid_;
  CameraSpec camera_;
  ErrorModel error_;
  ObservationKind kind_;
  Grid2D truth_;
  Cell2 agent_;
  Rng rng_;
};

}  // namespace ape
