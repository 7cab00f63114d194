// The 2D Active Visual Search POMDP (Hellwig et al. §IV-A) as a pomcp::Planner Model.
//
// State s = (map M, agent cell, believed object cells). The map is the agent's knowledge and
// the same for every particle, so the model keeps it as the real context and a simulation
// state holds only what differs: the hypothesis (an index into the PoseSpace), the agent cell
// and the cells observed during this simulation. A simulated cell's value follows from the
// hypothesis: object where the hypothesis has its cells, else what the real map knows, else
// empty. Every map operation is a bit-mask operation over precomputed camera footprints.
#pragma once

#include <cstdint>
#include <vector>

#include "active_pose_estimation/core/bit_mask.h"
#include "active_pose_estimation/core/grid.h"
#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/pomcp/planner.h"
#include "active_pose_estimation/search/pose_space.h"
#include "active_pose_estimation/search/search_options.h"

namespace ape {

enum Action : int { kNorth = 0, kEast = 1, kSouth = 2, kWest = 3 };
inline constexpr int kNumMoves = 4;
const char* actionName(int action);
int actionFromName(const std::string& name);  // "NORTH".."WEST"; -1 if unknown
// The cell one step from `c` in direction `action` (+y, +x, -y, -x).
Cell2 moveCell(Cell2 c, int action);

// A real observation. Grid: the classified cells of the view (cells[i] has value values[i]).
// Binary: one bit, "the target is seen in this image".
struct SearchObservation {
  ObservationKind kind = ObservationKind::kGrid;
  std::vector<int> cells;          // linear cell indices (grid kind)
  std::vector<CellValue> values;   // same length as cells
  bool target_seen = false;        // binary kind
};

struct SearchState {
  int32_t hypothesis = 0;  // index into the PoseSpace
  int32_t agent = 0;       // linear cell index
  CellMask seen;           // cells observed during this simulation (beyond the real map)
};

class SearchModel {
 public:
  using State = SearchState;
  using Observation = SearchObservation;
  static constexpr int kNumActions = kNumMoves;

  // `poses` must outlive the model. Throws std::invalid_argument on bad options.
  SearchModel(const SearchOptions& options, const PoseSpace* poses, Cell2 agent_start,
              const std::vector<Cell2>& known_blocked = {});

  // ---- the Model interface of pomcp::Planner
  bool isLegal(const State& s, int action) const { return neighbour_[s.agent * 4 + action] >= 0; }
  pomcp::StepResult step(const State& s, int action, State* next, Rng& rng) const;
  int rolloutAction(const State& s, Rng& rng) const;
  double observationLogLikelihood(const State& s, int action, const Observation& o) const;
  uint64_t observationKey(const Observation& o) const;
  void commit(int action, const Observation& o);
  State rebase(const State& s) const;
  void sampleConsistentStates(int n, Rng& rng, std::vector<State>* out) const;

  // ---- the real context
  const Grid2D& map() const { return map_; }
  Cell2 agentCell() const { return options_.grid.cell2(agent_); }
  int agentIndex() const { return agent_; }
  const CellMask& footprint(int agent_index) const { return footprint_[agent_index]; }
  const std::vector<int>& footprintCells(int agent_index) const {
    return footprint_cells_[agent_index];
  }
  const PoseSpace& poses() const { return *poses_; }
  const SearchOptions& options() const { return options_; }
  // The log-likelihood ratio of all real evidence for each hypothesis (0 = explains all):
  // every report of every cell so far, not only the latest.
  std::vector<double> hypothesisLogLikelihoods() const;
  // The real terminal test on a belief: the footprint holding most of the belief, its share,
  // and whether the search may stop (SearchOptions::terminal_belief_share).
  struct BeliefSummary {
    CellMask top_footprint;
    int top_hypothesis = -1;
    double top_share = 0.0;
    int distinct_footprints = 0;
    double entropy_bits = 0.0;  // over footprints
    bool terminal = false;
  };
  BeliefSummary summarise(const pomcp::Belief<State>& belief) const;

 private:
  struct View {
    CellMask footprint;
    bool target_seen;
  };

  // The rollout policies' moves; each returns -1 when it has no preference.
  int mostNewCellsMove(const State& s, const int* legal, int n, Rng& rng) const;
  int towardsHypothesisMove(const State& s) const;
  int towardsUnknownMove(const State& s, const int* legal, int n, Rng& rng) const;
  // Recomputes view_distance_ from known_ (a breadth-first search over agent cells), for
  // the coverage rollout policy only.
  void updateViewDistance();
  double mismatchLogRatio(int missed_object, int false_object) const;

  SearchOptions options_;
  const PoseSpace* poses_;
  int num_cells_;
  int active_words_;  // mask words that hold grid cells
  std::vector<int> neighbour_;               // [cell * 4 + action] -> cell or -1
  std::vector<CellMask> footprint_;          // per agent cell
  std::vector<std::vector<int>> footprint_cells_;
  double log_miss_;    // log(P(report non-object | object) / P(report object | object))
  double log_false_;   // log(P(report object | non-object) / P(report non-object | non-object))
  double log_binary_;  // log(P(bit wrong) / P(bit right))

  // Real context.
  Grid2D map_;
  int agent_;
  CellMask known_;         // cells not candidate
  CellMask confirmed_object_;  // cells observed as the target terminal_confirmations times in a row
  std::vector<int> object_streak_;  // per cell: consecutive observations as the target
  // Evidence: per cell, how often it was reported as the target and as anything else; each
  // report is an independent draw of the error model, so the counts give the posterior.
  std::vector<int> n_object_, n_nonobject_;
  int total_object_reports_ = 0;
  CellMask blocked_;
  std::vector<View> views_;  // binary evidence
  // Per agent cell: the fewest moves to a cell whose view holds a cell not yet known
  // (0: this view does; -1: none is left). The coverage rollout follows it downhill.
  std::vector<int> view_distance_;
};

}  // namespace ape
