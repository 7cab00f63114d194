// One episode of a phase (the 2D search or the 3D pose estimation), step by step: the loop
// plan -> move -> observe -> update that every caller shares. The caller owns the world (the
// headless grid or Bullet world, or the ROS graph): it hands the episode each real
// observation with the cell it was taken from, and carries out the action it gets back.
//
//   Episode<SearchModel> e(&model, planner_options, max_steps);
//   e.startFromPrior();
//   for (Decision d = e.observe(world.observe(), world.agentCell());
//        !d.done; d = e.observe(world.observe(), world.agentCell()))
//     if (!world.move(d.action, &error)) e.stop(StopReason::kMoveFailed, error);
//
// Stop rules, in this order, after each update: the model's terminal rule (its summarise());
// the settle rule, when set (setSettleViews); the refute rule, when set (setRefuteViews);
// the step budget; a stop() by the caller (a
// refused move, a cancel). A view taken from another cell than the last action leads to
// (the camera moved by someone else, or a simulator that restarted) relocates the real
// context there before the update, so the belief stays right; so does every view in passive
// mode (plan_actions false).
//
// A Model here is a pomcp::Planner Model (planner.h) with, in addition:
//   pomcp::BeliefSummary summarise(const Belief<State>&) const;  // its terminal rule
//   int agentIndex() const;  Cell2 agentCell() const;  void setAgentCell(Cell2 cell);
//   const CameraCells& cameras() const;  // the cells the camera may be over
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "active_pose_estimation/core/grid.h"
#include "active_pose_estimation/core/grid_moves.h"
#include "active_pose_estimation/pomcp/hypothesis_belief.h"
#include "active_pose_estimation/pomcp/planner.h"

namespace ape {
namespace pomcp {

enum class StopReason {
  kNone,        // still running
  kTerminal,    // the model's terminal rule holds
  kSettled,     // the belief has concentrated and the latest views changed nothing
  kBudget,      // the step budget is spent
  kMoveFailed,  // the world refused or could not carry out a move
  kCancelled,   // the caller ended it (e.g. an action's cancel)
  kError,       // something else ended it; see Episode::stopMessage()
  kRefuted,     // what the phase was given is not the target (Episode::setRefuteViews)
};
const char* toString(StopReason r);
// The phase ended by one of its own stop rules (terminal or settled), so its belief is its
// answer; any other end (the budget, a failure, a cancel) leaves it without one.
inline bool concluded(StopReason r) {
  return r == StopReason::kTerminal || r == StopReason::kSettled;
}
// The same for a stop reason's name (toString), e.g. from an action's result.
bool concluded(const std::string& stop_name);

// One used view.
struct StepRecord {
  int step = 0;              // 0: the first view; then one per move (or used view, passive)
  int action = -1;           // the move that led to this view; -1: none
  Cell2 agent;               // the cell the view was taken from
  bool relocated = false;    // not where `action` leads: the real context was moved there
  UpdateStats update;        // what the belief update did
  BeliefSummary belief;      // the belief after it
  double planning_ms = 0.0;  // the plan that chose `action`
  int simulations = 0;
};

// What to do next: stop, or carry out `action` (-1 in passive mode: just send the next view).
struct Decision {
  bool done = false;
  int action = -1;
};

template <class Model>
class Episode {
 public:
  using State = typename Model::State;
  using Observation = typename Model::Observation;

  // `model` must outlive the episode. max_steps >= 1: moves (active) or views after the
  // first (passive) before the budget ends it. plan_actions false: passive, never plans.
  Episode(Model* model, const PlannerOptions& options, int max_steps, bool plan_actions = true)
      : model_(model),
        planner_(model, options),
        max_steps_(max_steps),
        plan_actions_(plan_actions) {
    if (max_steps_ < 1) throw std::invalid_argument("episode: max_steps must be >= 1");
  }

  // Who chooses the moves instead of the planner (a baseline, search/baseline_policies.h):
  // called after each view's update, with the belief and the model's context as they now
  // are; it must return a legal action (else the episode ends with kError). Its time is
  // the step's planning_ms, its simulations 0. Unset: the planner plans.
  void setPolicy(std::function<int()> policy) { policy_ = std::move(policy); }

  // The settle rule: the phase also ends (kSettled) once `views` views in a row left the
  // belief concentrated on the same group (BeliefSummary::concentrated, the same top_key),
  // decided no cell the real map did not know (BeliefSummary::known unchanged), found no
  // other waiting cell of the top group contradicted (BeliefSummary::contradicted_cells
  // unchanged) and none disputed (reported empty and object by different views: flips, which
  // can make a wrong group look whole). The terminal rule waits for confirmations that such
  // views cannot bring (a voxel that only one view shows, hidden from the others by
  // something the map does not know; a cell that an object between the hypotheses covers too
  // little of, reported empty by every view while the belief still holds the group):
  // repeating them changes nothing. 0 (the default): off.
  void setSettleViews(int views) {
    if (views < 0) throw std::invalid_argument("episode: settle views must be >= 0");
    settle_views_ = views;
  }
  int settleViews() const { return settle_views_; }

  // The refute rule: the phase ends (kRefuted, not concluded) once `views` views in a row
  // found that the object the top group lies on cannot be the target (BeliefSummary::refuted:
  // an object of its colour and another shape, where the phase was sent). 0 (the default):
  // off.
  void setRefuteViews(int views) {
    if (views < 0) throw std::invalid_argument("episode: refute views must be >= 0");
    refute_views_ = views;
  }

  // Continues an episode that its stop rules ended (not a cancel): the stop is cleared, the
  // settle and refute counts restart, the step count and the budget go on, and the belief is
  // drawn afresh from the model's prior (after the caller changed its context, e.g. excluded
  // hypotheses). The next observe() takes a view from wherever the camera now is.
  void resume() {
    reason_ = StopReason::kNone;
    message_.clear();
    pending_action_ = -1;
    unchanged_views_ = refuted_views_ = 0;
    planner_.initialiseBelief();
  }

  // Called with each step's record as it is made (e.g. to print progress).
  void setOnStep(std::function<void(const StepRecord&)> on_step) { on_step_ = std::move(on_step); }

  // The prior: the model's consistent states, or a given belief (the hand-off).
  void startFromPrior() { planner_.initialiseBelief(); }
  void startFrom(Belief<State> belief) { planner_.setBelief(std::move(belief)); }

  // The real observation `o`, taken from `agent` (the camera's cell). Updates the belief,
  // applies the stop rules and returns the next move, or done.
  Decision observe(const Observation& o, Cell2 agent) {
    if (done()) return Decision{true, -1};
    if (!model_->cameras().contains(agent)) {
      stop(StopReason::kError, "a view from off the grid (" + std::to_string(agent.x) + ", " +
                                   std::to_string(agent.y) + "; the camera's cells are " +
                                   model_->cameras().describe() + ")");
      return Decision{true, -1};
    }
    StepRecord r;
    r.step = records_.empty() ? 0 : records_.back().step + 1;
    r.action = pending_action_;
    r.agent = agent;
    r.planning_ms = pending_planning_ms_;
    r.simulations = pending_simulations_;
    int action = pending_action_;
    const Cell2 expected =
        action >= 0 ? moveCell(model_->agentCell(), action) : model_->agentCell();
    if (agent != expected) {
      model_->setAgentCell(agent);
      planner_.relocate();
      r.relocated = true;
      action = -1;
    }
    pending_action_ = -1;
    r.update = planner_.update(action, o);
    r.belief = model_->summarise(planner_.belief());
    records_.push_back(r);
    if (on_step_) on_step_(r);
    if (r.belief.terminal) return finish(StopReason::kTerminal);
    if (settles(r)) return finish(StopReason::kSettled);
    refuted_views_ = r.belief.refuted ? refuted_views_ + 1 : 0;
    if (refute_views_ > 0 && refuted_views_ >= refute_views_) {
      message_ = "the object there is of the target's colour, but of no hypothesis's shape";
      return finish(StopReason::kRefuted);
    }
    if (r.step >= max_steps_) return finish(StopReason::kBudget);
    if (!plan_actions_) return Decision{false, -1};
    int next = -1;
    double elapsed_ms = 0.0;
    int simulations = 0;
    if (policy_) {
      const auto t0 = std::chrono::steady_clock::now();
      next = policy_();
      elapsed_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (next < 0 || next >= Model::kNumActions ||
          !model_->cameras().contains(moveCell(model_->agentCell(), next))) {
        stop(StopReason::kError, "the policy chose no legal move (" + std::to_string(next) + ")");
        return Decision{true, -1};
      }
    } else {
      next = planner_.plan();
      const PlanStats& ps = planner_.lastPlanStats();
      elapsed_ms = ps.elapsed_ms;
      simulations = ps.simulations;
    }
    planning_ms_.push_back(elapsed_ms);
    pending_action_ = next;
    pending_planning_ms_ = elapsed_ms;
    pending_simulations_ = simulations;
    return Decision{false, next};
  }

  // Ends the episode (a refused move, a cancel, an error); the belief stays as it is.
  void stop(StopReason reason, std::string message = {}) {
    if (done()) return;
    reason_ = reason;
    message_ = std::move(message);
    pending_action_ = -1;
  }

  bool done() const { return reason_ != StopReason::kNone; }
  StopReason stopReason() const { return reason_; }
  const std::string& stopMessage() const { return message_; }
  // Moves made (active) or views used after the first (passive).
  int steps() const { return records_.empty() ? 0 : records_.back().step; }
  int maxSteps() const { return max_steps_; }
  // The action returned by the latest observe(), not yet followed by a view; -1: none.
  int pendingAction() const { return pending_action_; }
  const std::vector<StepRecord>& records() const { return records_; }
  // The belief summary after the latest view (empty before the first).
  BeliefSummary summary() const {
    return records_.empty() ? BeliefSummary{} : records_.back().belief;
  }
  // The planning time of every plan, in order (also a last plan whose move then failed).
  const std::vector<double>& planningMs() const { return planning_ms_; }

  Model& model() { return *model_; }
  const Model& model() const { return *model_; }
  Planner<Model>& planner() { return planner_; }
  const Planner<Model>& planner() const { return planner_; }

 private:
  Decision finish(StopReason reason) {
    reason_ = reason;
    return Decision{true, -1};
  }
  // Counts the views in a row that changed nothing against the view before them (records_
  // ends with r).
  bool settles(const StepRecord& r) {
    if (settle_views_ == 0) return false;
    const BeliefSummary& now = r.belief;
    const BeliefSummary* before =
        records_.size() >= 2 ? &records_[records_.size() - 2].belief : nullptr;
    const bool unchanged = before && now.concentrated && now.top_key == before->top_key &&
                           now.known == before->known && now.disputed_cells == 0 &&
                           now.contradicted_cells == before->contradicted_cells;
    unchanged_views_ = unchanged ? unchanged_views_ + 1 : 0;
    return unchanged_views_ >= settle_views_;
  }

  Model* model_;
  Planner<Model> planner_;
  int max_steps_;
  bool plan_actions_;
  std::function<void(const StepRecord&)> on_step_;
  std::function<int()> policy_;
  std::vector<StepRecord> records_;
  std::vector<double> planning_ms_;
  int pending_action_ = -1;
  double pending_planning_ms_ = 0.0;
  int pending_simulations_ = 0;
  int settle_views_ = 0;
  int unchanged_views_ = 0;
  int refute_views_ = 0;
  int refuted_views_ = 0;
  StopReason reason_ = StopReason::kNone;
  std::string message_;
};

// What every phase's result holds, read off a finished episode.
struct EpisodeOutcome {
  StopReason stop = StopReason::kNone;
  bool terminal() const { return stop == StopReason::kTerminal; }  // by the terminal rule
  bool concluded() const { return pomcp::concluded(stop); }        // terminal or settled
  int steps = 0;                    // moves made (views used after the first, passive)
  std::vector<double> planning_ms;  // every plan
  std::string error;                // why a refused move or an error ended it
};

template <class Model>
EpisodeOutcome outcomeOf(const Episode<Model>& e) {
  EpisodeOutcome o;
  o.stop = e.stopReason();
  o.steps = e.steps();
  o.planning_ms = e.planningMs();
  if (o.stop == StopReason::kMoveFailed || o.stop == StopReason::kError) o.error = e.stopMessage();
  return o;
}

// The world of an episode, behind a small interface so that the headless grid and Bullet
// worlds and the tests can stand in for each other (the ROS graph drives Episode itself).
template <class Observation>
class EpisodeWorld {
 public:
  virtual ~EpisodeWorld() = default;
  virtual Cell2 agentCell() const = 0;
  // Moves one cell; false (and *error set, nothing changed) when the move is refused.
  virtual bool move(int action, std::string* error) = 0;
  // What the camera reports from the current cell.
  virtual Observation observe() = 0;
};

// Runs `episode` (started) in `world` until it is done; a refused move stops it, and so does
// `cancelled` (when given) returning true before a view: kCancelled, e.g. when a signal asks
// the program to end, so that a long episode need not run to its end first.
template <class Model>
void runEpisode(Episode<Model>& episode, EpisodeWorld<typename Model::Observation>& world,
                const std::function<bool()>& cancelled = {}) {
  for (;;) {
    if (cancelled && cancelled()) {
      episode.stop(StopReason::kCancelled, "cancelled");
      return;
    }
    const typename Model::Observation o = world.observe();
    const Decision d = episode.observe(o, world.agentCell());
    if (d.done) return;
    std::string error;
    if (!world.move(d.action, &error)) {
      episode.stop(StopReason::kMoveFailed, error);
      return;
    }
  }
}

inline const char* toString(StopReason r) {
  switch (r) {
    case StopReason::kNone:
      return "running";
    case StopReason::kTerminal:
      return "terminal";
    case StopReason::kSettled:
      return "settled";
    case StopReason::kBudget:
      return "budget";
    case StopReason::kMoveFailed:
      return "move_failed";
    case StopReason::kCancelled:
      return "cancelled";
    case StopReason::kError:
      return "error";
    case StopReason::kRefuted:
      return "refuted";
  }
  return "?";
}

inline bool concluded(const std::string& stop_name) {
  return stop_name == toString(StopReason::kTerminal) ||
         stop_name == toString(StopReason::kSettled);
}

}  // namespace pomcp
}  // namespace ape
