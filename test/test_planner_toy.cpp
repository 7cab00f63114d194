// pomcp::Planner and pomcp::Episode on a toy model, independent of the package's models and
// of config/ape.yaml's tuning: the tiger problem (Kaelbling, Littman & Cassandra 1998).
// A tiger is behind the left or the right door. Listening costs 1 and reports the tiger's
// side correctly with probability 0.85; opening the tiger's door costs 100, the other door
// pays 10, and opening ends the episode.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "active_pose_estimation/pomcp/episode.h"
#include "active_pose_estimation/pomcp/planner.h"

namespace ape {
namespace {

enum TigerAction { kListen = 0, kOpenLeft = 1, kOpenRight = 2 };
enum Heard : int { kHeardLeft = 0, kHeardRight = 1 };

struct TigerState {
  int tiger = 0;  // 0 left, 1 right
  int hypothesis = 0;
  int agent = 0;
};

struct TigerObservation {
  int heard = kHeardLeft;
};

class Tiger {
 public:
  using State = TigerState;
  using Observation = TigerObservation;
  static constexpr int kNumActions = 3;
  static constexpr double kAccuracy = 0.85;

  bool isLegal(const State&, int) const { return true; }
  pomcp::StepResult step(const State& s, int action, State* next, Rng& rng) const {
    *next = s;
    pomcp::StepResult r;
    if (action == kListen) {
      const bool right = rng.bernoulli(kAccuracy) ? s.tiger == 1 : s.tiger == 0;
      r.observation_key = right ? kHeardRight : kHeardLeft;
      r.reward = -1.0;
      return r;
    }
    const int opened = action == kOpenLeft ? 0 : 1;
    r.reward = opened == s.tiger ? -100.0 : 10.0;
    r.terminal = true;
    r.observation_key = 2;
    return r;
  }
  int rolloutAction(const State&, Rng& rng) const { return static_cast<int>(rng.uniformInt(3)); }
  double observationLogLikelihood(const State& s, int action, const Observation& o) const {
    if (action != kListen && action >= 0) return 0.0;
    const bool matches = (o.heard == kHeardRight) == (s.tiger == 1);
    return matches ? 0.0 : std::log((1 - kAccuracy) / kAccuracy);
  }
  uint64_t observationKey(const Observation& o) const { return static_cast<uint64_t>(o.heard); }
  void commit(int, const Observation&) { ++commits; }
  State rebase(const State& s) const { return s; }
  void sampleConsistentStates(int n, Rng& rng, std::vector<State>* out) const {
    for (int i = 0; i < n; ++i) {
      State s;
      s.tiger = static_cast<int>(rng.uniformInt(2));
      out->push_back(s);
    }
  }
  // The pomcp::Episode interface: the tiger problem has one "cell".
  pomcp::BeliefSummary summarise(const pomcp::Belief<State>& b) const {
    pomcp::BeliefSummary out = pomcp::groupBelief(b, [](int) { return uint64_t{0}; });
    out.top_share = shareRight(b) > 0.5 ? shareRight(b) : 1 - shareRight(b);
    out.terminal = out.top_share >= terminal_share;
    return out;
  }
  static double shareRight(const pomcp::Belief<State>& b) {
    double w = 0;
    for (size_t i = 0; i < b.particles.size(); ++i)
      w += b.particles[i].tiger == 1 ? b.weights[i] : 0;
    return w;
  }
  Cell2 agentCell() const { return Cell2{0, 0}; }
  int agentIndex() const { return 0; }
  void setAgentCell(Cell2) {}
  const GridSpec& grid() const { return grid_; }
  const CameraCells& cameras() const { return cameras_; }

  int commits = 0;
  double terminal_share = 2.0;  // never, unless a test sets it

 private:
  GridSpec grid_{1, 1, 1, 1.0};
  CameraCells cameras_{grid_};
};

static_assert(pomcp::IsModel<Tiger>::value, "the toy model satisfies the Model concept");

// The tiger with a generative step that takes at least kStepMs of wall-clock time (it sleeps):
// every simulation makes at least one step, so a time budget of B ms allows at most B / kStepMs
// simulations on any machine, however fast, and a slow machine only allows fewer.
class SlowTiger : public Tiger {
 public:
  static constexpr double kStepMs = 0.5;
  pomcp::StepResult step(const State& s, int action, State* next, Rng& rng) const {
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(kStepMs));
    return Tiger::step(s, action, next, rng);
  }
};
static_assert(pomcp::IsModel<SlowTiger>::value, "the slow tiger too");

pomcp::PlannerOptions options(int n_sim = 2000, uint64_t seed = 1) {
  pomcp::PlannerOptions o;
  o.num_simulations = n_sim;
  o.num_particles = 500;
  o.discount = 0.95;
  o.max_depth = 20;
  o.exploration_constant = 50.0;  // of the order of the rewards
  o.reinvigoration_fraction = 0.0;
  o.reinvigoration_log_ratio = -100.0;
  o.seed = seed;
  return o;
}

pomcp::Belief<TigerState> beliefWithShareRight(double share, int n = 1000) {
  pomcp::Belief<TigerState> b;
  for (int i = 0; i < n; ++i) {
    TigerState s;
    s.tiger = i < share * n ? 1 : 0;
    b.particles.push_back(s);
  }
  return b;
}

TEST(PlannerToy, ListensWhenUnsureAndOpensTheSafeDoorWhenSure) {
  Tiger tiger;
  pomcp::Planner<Tiger> planner(&tiger, options());
  planner.initialiseBelief();
  EXPECT_EQ(planner.plan(), kListen) << "opening at 50 / 50 is worth -45 on average";
  // The tiger was heard on the right three times: open the left door.
  planner.setBelief(beliefWithShareRight(0.995));
  EXPECT_EQ(planner.plan(), kOpenLeft);
  planner.setBelief(beliefWithShareRight(0.005));
  EXPECT_EQ(planner.plan(), kOpenRight);
}

TEST(PlannerToy, TheRealActionIsTheBestValueOrTheMostVisited) {
  // The same simulations (same seed) under both rules: greedy takes the action of the highest
  // value, robust the most visited one. Few simulations, so that the two disagree sometimes.
  int disagree = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    Tiger tiger;
    pomcp::PlannerOptions o = options(12, seed);
    pomcp::Planner<Tiger> greedy(&tiger, o);
    o.select_by_visits = true;
    pomcp::Planner<Tiger> robust(&tiger, o);
    greedy.setBelief(beliefWithShareRight(0.9));
    robust.setBelief(beliefWithShareRight(0.9));
    const int g = greedy.plan(), r = robust.plan();
    const auto stats = greedy.rootActionStats();
    ASSERT_EQ(stats, robust.rootActionStats()) << "the rule only picks; it does not plan";
    int best_value = 0, most_visited = 0;
    for (int a = 1; a < 3; ++a) {
      if (stats[a].second > stats[best_value].second) best_value = a;
      if (stats[a].first > stats[most_visited].first) most_visited = a;
    }
    EXPECT_EQ(g, best_value) << "seed " << seed;
    EXPECT_EQ(r, most_visited) << "seed " << seed;
    EXPECT_NEAR(greedy.lastPlanStats().root_value, stats[g].second, 1e-12);
    disagree += best_value != most_visited;
  }
  EXPECT_GT(disagree, 0) << "no seed tells the two rules apart: the test would prove nothing";
}

TEST(PlannerToy, UcbVisitsEveryActionAndFavoursTheBest) {
  Tiger tiger;
  pomcp::Planner<Tiger> planner(&tiger, options(3000));
  planner.setBelief(beliefWithShareRight(0.995));
  planner.plan();
  const auto stats = planner.rootActionStats();
  int total = 0;
  for (const auto& s : stats) {
    EXPECT_GT(s.first, 0) << "UCB tries every action";
    total += s.first;
  }
  EXPECT_EQ(total, 3000);
  EXPECT_GT(stats[kOpenLeft].first, stats[kOpenRight].first * 5)
      << "the door with the tiger behind it (-100) gets few visits";
  EXPECT_NEAR(stats[kOpenRight].second, -100.0 * 0.995 + 10 * 0.005, 8.0);
}

TEST(PlannerToy, TheBeliefUpdateWeighsParticlesByTheLikelihood) {
  Tiger tiger;
  pomcp::Planner<Tiger> planner(&tiger, options());
  planner.setBelief(beliefWithShareRight(0.5, 2000));
  const auto u = planner.update(kListen, TigerObservation{kHeardRight});
  EXPECT_EQ(tiger.commits, 1) << "the real context is advanced once";
  EXPECT_EQ(u.consistent, 1000);
  EXPECT_EQ(u.reinvigorated, 0);
  EXPECT_FALSE(u.rebuilt);
  EXPECT_EQ(static_cast<int>(planner.belief().particles.size()), 500) << "K particles kept";
  // Bayes: P(right | heard right) = 0.85; systematic resampling keeps it to 1 / K.
  EXPECT_NEAR(Tiger::shareRight(planner.belief()), 0.85, 0.01);
  planner.update(kListen, TigerObservation{kHeardRight});
  EXPECT_NEAR(Tiger::shareRight(planner.belief()), 0.85 * 0.85 / (0.85 * 0.85 + 0.15 * 0.15), 0.02);
}

TEST(PlannerToy, ReinvigorationDrawsFreshParticlesAndRebuildsAnUnexplainableBelief) {
  Tiger tiger;
  pomcp::PlannerOptions o = options();
  o.reinvigoration_fraction = 0.5;
  pomcp::Planner<Tiger> planner(&tiger, o);
  planner.setBelief(beliefWithShareRight(0.5, 2000));
  auto u = planner.update(kListen, TigerObservation{kHeardRight});
  EXPECT_EQ(u.reinvigorated, 250);
  EXPECT_FALSE(u.rebuilt);
  // Half resampled (0.85 right), half fresh from the consistent states (0.5 right).
  EXPECT_NEAR(Tiger::shareRight(planner.belief()), 0.5 * 0.85 + 0.5 * 0.5, 0.06);

  // Every particle says left; the right is heard, and the rebuild threshold is above the
  // mismatch's log-ratio (log(0.15 / 0.85) = -1.73): the belief is drawn anew.
  o.reinvigoration_fraction = 0.0;
  o.reinvigoration_log_ratio = -1.0;
  pomcp::Planner<Tiger> strict(&tiger, o);
  strict.setBelief(beliefWithShareRight(0.0));
  u = strict.update(kListen, TigerObservation{kHeardRight});
  EXPECT_TRUE(u.rebuilt);
  EXPECT_EQ(u.reinvigorated, 500);
  EXPECT_NEAR(u.best_log_ratio, std::log(0.15 / 0.85), 1e-12);
  EXPECT_NEAR(Tiger::shareRight(strict.belief()), 0.5, 0.1);
  // Below the threshold nothing is rebuilt, and every particle keeps saying left.
  o.reinvigoration_log_ratio = -2.0;
  pomcp::Planner<Tiger> lenient(&tiger, o);
  lenient.setBelief(beliefWithShareRight(0.0));
  EXPECT_FALSE(lenient.update(kListen, TigerObservation{kHeardRight}).rebuilt);
  EXPECT_EQ(Tiger::shareRight(lenient.belief()), 0.0);
}

TEST(PlannerToy, TheSubtreeOfTheRealStepIsReused) {
  Tiger tiger;
  pomcp::Planner<Tiger> planner(&tiger, options(500));
  planner.initialiseBelief();
  ASSERT_EQ(planner.plan(), kListen);
  const int listen_visits = planner.rootActionStats()[kListen].first;
  const auto u = planner.update(kListen, TigerObservation{kHeardLeft});
  EXPECT_TRUE(u.tree_reused);
  // The new root is the (listen, heard left) node: about half of listen's visits, and its
  // actions expanded already.
  const auto reused = planner.rootActionStats();
  ASSERT_EQ(reused.size(), 3u);
  int visits = 0;
  for (const auto& s : reused) visits += s.first;
  EXPECT_GT(visits, listen_visits / 4);
  EXPECT_LT(visits, listen_visits);

  pomcp::PlannerOptions o = options(500);
  o.reuse_tree = false;
  pomcp::Planner<Tiger> fresh(&tiger, o);
  fresh.initialiseBelief();
  fresh.plan();
  EXPECT_FALSE(fresh.update(kListen, TigerObservation{kHeardLeft}).tree_reused);
  EXPECT_TRUE(fresh.rootActionStats().empty()) << "a dropped tree starts unexpanded";
  // An observation without an action (-1) never reuses the tree.
  EXPECT_FALSE(planner.update(-1, TigerObservation{kHeardLeft}).tree_reused);
}

TEST(PlannerToy, AFixedNumberOfSimulationsOrATimeBudget) {
  Tiger tiger;
  pomcp::PlannerOptions o = options(37);
  pomcp::Planner<Tiger> counted(&tiger, o);
  counted.initialiseBelief();
  counted.plan();
  EXPECT_EQ(counted.lastPlanStats().simulations, 37);
  // With a time budget, N_sim is ignored both ways and the budget decides the count: planning
  // goes on until the budget is spent (however slow the machine), past an N_sim of 1, and stops
  // once it is spent, long before an N_sim of a million. The planner looks at the clock every
  // 16 simulations: at most 15 more than the budget allows. (No wall-clock bound: the count's
  // ceiling comes from the slow tiger's minimum step time, which a slow machine only lengthens.)
  SlowTiger slow;
  const double budget_ms = 20.0;
  const int allowed = static_cast<int>(budget_ms / SlowTiger::kStepMs);
  for (const int n_sim : {1, 1000000}) {
    o.num_simulations = n_sim;
    o.time_budget_ms = budget_ms;
    pomcp::Planner<SlowTiger> timed(&slow, o);
    timed.initialiseBelief();
    timed.plan();
    const pomcp::PlanStats& st = timed.lastPlanStats();
    std::printf("[ measured ] N_sim %d, budget %.0f ms: %d simulations in %.2f ms\n", n_sim,
                budget_ms, st.simulations, st.elapsed_ms);
    EXPECT_GE(st.elapsed_ms, budget_ms) << "N_sim " << n_sim << ": stopped before the budget";
    if (n_sim == 1) {
      EXPECT_GT(st.simulations, 1) << "N_sim stopped it, not the budget";
    }
    EXPECT_LE(st.simulations, allowed + 15) << "N_sim " << n_sim << ": the budget did not stop it";
  }
}

TEST(PlannerToy, TheSameSeedPlansTheSame) {
  auto plan = [](uint64_t seed) {
    Tiger tiger;
    pomcp::Planner<Tiger> p(&tiger, options(80, seed));
    p.initialiseBelief();
    p.plan();
    return p.rootActionStats();
  };
  EXPECT_EQ(plan(4), plan(4));
  EXPECT_NE(plan(4), plan(5));
}

TEST(EpisodeToy, StopsOnTheTerminalRuleOrTheBudgetAndCountsSteps) {
  Tiger tiger;
  tiger.terminal_share = 0.97;  // sure enough after three concordant reports
  pomcp::Episode<Tiger> e(&tiger, options(300), 10);
  e.startFromPrior();
  int moves = 0;
  pomcp::Decision d = e.observe(TigerObservation{kHeardRight}, Cell2{0, 0});
  while (!d.done) {
    ++moves;
    d = e.observe(TigerObservation{kHeardRight}, Cell2{0, 0});
  }
  EXPECT_EQ(e.stopReason(), pomcp::StopReason::kTerminal);
  EXPECT_EQ(e.steps(), moves);
  EXPECT_EQ(static_cast<int>(e.records().size()), moves + 1);
  EXPECT_GE(e.summary().top_share, 0.97);
  EXPECT_EQ(static_cast<int>(e.planningMs().size()), moves);

  Tiger undecided;  // reports that contradict each other never settle it: the budget ends it
  undecided.terminal_share = 0.999;
  pomcp::Episode<Tiger> b(&undecided, options(50), 4);
  b.startFromPrior();
  int k = 0;
  for (d = b.observe(TigerObservation{kHeardLeft}, Cell2{0, 0}); !d.done;
       d = b.observe(TigerObservation{++k % 2 ? kHeardRight : kHeardLeft}, Cell2{0, 0})) {
  }
  EXPECT_EQ(b.stopReason(), pomcp::StopReason::kBudget);
  EXPECT_EQ(b.steps(), 4);
  EXPECT_TRUE(b.observe(TigerObservation{kHeardLeft}, Cell2{0, 0}).done) << "done stays done";
  EXPECT_EQ(b.steps(), 4);
}

TEST(EpisodeToy, PassiveEpisodesNeverPlanAndAStopEndsTheEpisode) {
  Tiger tiger;
  pomcp::Episode<Tiger> passive(&tiger, options(50), 3, /*plan_actions=*/false);
  passive.startFromPrior();
  const pomcp::Decision d = passive.observe(TigerObservation{kHeardLeft}, Cell2{0, 0});
  EXPECT_FALSE(d.done);
  EXPECT_EQ(d.action, -1);
  EXPECT_TRUE(passive.planningMs().empty());
  passive.stop(pomcp::StopReason::kCancelled, "cancelled by the caller");
  EXPECT_TRUE(passive.done());
  EXPECT_EQ(passive.stopReason(), pomcp::StopReason::kCancelled);
  EXPECT_EQ(passive.stopMessage(), "cancelled by the caller");
  EXPECT_TRUE(passive.observe(TigerObservation{kHeardLeft}, Cell2{0, 0}).done);
  // A view from off the grid ends an episode with an error, never a crash.
  Tiger other;
  pomcp::Episode<Tiger> e(&other, options(50), 3);
  e.startFromPrior();
  EXPECT_TRUE(e.observe(TigerObservation{kHeardLeft}, Cell2{1, 0}).done);
  EXPECT_EQ(e.stopReason(), pomcp::StopReason::kError);
}

// The tiger whose belief summaries are scripted, one per view (the last one repeats), to
// drive the episode's settle rule.
class ScriptedTiger : public Tiger {
 public:
  pomcp::BeliefSummary summarise(const pomcp::Belief<State>&) const {
    const size_t i = std::min(views++, script.size() - 1);
    return script[i];
  }
  std::vector<pomcp::BeliefSummary> script;
  mutable size_t views = 0;
};
static_assert(pomcp::IsModel<ScriptedTiger>::value, "the scripted tiger too");

pomcp::BeliefSummary summaryOf(uint64_t key, bool concentrated, int known,
                               bool contradicted = false, bool disputed = false) {
  pomcp::BeliefSummary s;
  s.top_hypothesis = 0;
  s.top_key = key;
  s.top_share = concentrated ? 0.95 : 0.5;
  s.concentrated = concentrated;
  s.known = known;
  s.contradicted_cells = contradicted ? 1 : 0;
  s.disputed_cells = disputed ? 1 : 0;
  return s;
}

// Runs a scripted episode until it ends; returns its steps.
int runScripted(ScriptedTiger* tiger, int settle_views, int max_steps, pomcp::StopReason* why) {
  pomcp::Episode<ScriptedTiger> e(tiger, options(20), max_steps);
  e.setSettleViews(settle_views);
  e.startFromPrior();
  for (pomcp::Decision d = e.observe(TigerObservation{kHeardLeft}, Cell2{0, 0}); !d.done;
       d = e.observe(TigerObservation{kHeardLeft}, Cell2{0, 0})) {
  }
  *why = e.stopReason();
  return e.steps();
}

TEST(EpisodeToy, TheSettleRuleEndsAfterViewsThatChangedNothing) {
  pomcp::StopReason why;
  ScriptedTiger still;  // concentrated from the first view on, nothing new ever decided
  still.script = {summaryOf(7, true, 10)};
  EXPECT_EQ(runScripted(&still, 3, 50, &why), 3);  // views 1, 2 and 3 repeat view 0
  EXPECT_EQ(why, pomcp::StopReason::kSettled);
  EXPECT_TRUE(pomcp::concluded(why));

  ScriptedTiger off;  // 0: no settle rule, the budget ends the same episode
  off.script = still.script;
  EXPECT_EQ(runScripted(&off, 0, 8, &why), 8);
  EXPECT_EQ(why, pomcp::StopReason::kBudget);
  EXPECT_FALSE(pomcp::concluded(why));

  // Each kind of change starts the count again: a newly decided cell, another top group, a
  // belief that is not concentrated, a waiting cell newly contradicted (and one no longer
  // contradicted); a contradiction that stays is no change.
  ScriptedTiger changing;
  changing.script = {summaryOf(7, true, 10), summaryOf(7, true, 10), summaryOf(7, true, 11),
                     summaryOf(7, true, 11), summaryOf(8, true, 11), summaryOf(8, true, 11),
                     summaryOf(8, false, 11), summaryOf(8, true, 11), summaryOf(8, true, 11, true),
                     summaryOf(8, true, 11)};
  // Views 0..9 follow the script; unchanged from view 10 on (view 8 brought the contradiction,
  // view 9 took it away): 10, 11, 12 end it at the third.
  EXPECT_EQ(runScripted(&changing, 3, 50, &why), 12);
  EXPECT_EQ(why, pomcp::StopReason::kSettled);

  ScriptedTiger stays;  // a waiting cell contradicted in every view: nothing changes
  stays.script = {summaryOf(7, true, 10, true)};
  EXPECT_EQ(runScripted(&stays, 3, 50, &why), 3);
  EXPECT_EQ(why, pomcp::StopReason::kSettled);

  ScriptedTiger disputed;  // reported object by some views, empty by others: flips, no end
  disputed.script = {summaryOf(7, true, 10, true, true)};
  EXPECT_EQ(runScripted(&disputed, 3, 20, &why), 20);
  EXPECT_EQ(why, pomcp::StopReason::kBudget);

  ScriptedTiger budget;  // a run of unchanged views shorter than the rule: the budget
  budget.script = still.script;
  EXPECT_EQ(runScripted(&budget, 5, 4, &why), 4);
  EXPECT_EQ(why, pomcp::StopReason::kBudget);

  Tiger tiger;
  pomcp::Episode<Tiger> e(&tiger, options(20), 5);
  EXPECT_THROW(e.setSettleViews(-1), std::invalid_argument);
}

pomcp::BeliefSummary refutedSummary(bool refuted) {
  pomcp::BeliefSummary s = summaryOf(7, false, 10);
  s.refuted = refuted;
  return s;
}

TEST(EpisodeToy, TheRefuteRuleEndsAfterViewsInARowThatRefuteTheTopGroup) {
  // Refuted at views 1 and 3, then from view 5 on: the run of two ends it at view 6.
  ScriptedTiger tiger;
  tiger.script = {refutedSummary(false), refutedSummary(true), refutedSummary(false),
                  refutedSummary(true),  refutedSummary(false), refutedSummary(true)};
  pomcp::Episode<ScriptedTiger> e(&tiger, options(20), 50);
  e.setRefuteViews(2);
  e.startFromPrior();
  pomcp::Decision d = e.observe(TigerObservation{kHeardLeft}, Cell2{0, 0});
  while (!d.done) d = e.observe(TigerObservation{kHeardLeft}, Cell2{0, 0});
  EXPECT_EQ(e.stopReason(), pomcp::StopReason::kRefuted);
  EXPECT_EQ(e.steps(), 6);
  EXPECT_FALSE(pomcp::concluded(e.stopReason()));
  EXPECT_STREQ(pomcp::toString(pomcp::StopReason::kRefuted), "refuted");

  // Resumed, it goes on from a fresh belief: the stop is cleared, the steps count on, the run
  // starts again (two more refuted views), and the budget is the episode's.
  e.resume();
  EXPECT_FALSE(e.done());
  EXPECT_EQ(e.pendingAction(), -1);
  d = e.observe(TigerObservation{kHeardLeft}, Cell2{0, 0});
  EXPECT_FALSE(d.done) << "one refuted view after the resume is not a run of two";
  while (!d.done) d = e.observe(TigerObservation{kHeardLeft}, Cell2{0, 0});
  EXPECT_EQ(e.stopReason(), pomcp::StopReason::kRefuted);
  EXPECT_EQ(e.steps(), 8);

  // Off (the default), the same script runs to the budget.
  ScriptedTiger off;
  off.script = tiger.script;
  pomcp::StopReason why;
  EXPECT_EQ(runScripted(&off, 0, 9, &why), 9);
  EXPECT_EQ(why, pomcp::StopReason::kBudget);
  EXPECT_THROW(e.setRefuteViews(-1), std::invalid_argument);
}

TEST(EpisodeToy, OnlyTheTerminalAndSettleRulesConcludeAPhase) {
  using pomcp::StopReason;
  for (StopReason r : {StopReason::kNone, StopReason::kTerminal, StopReason::kSettled,
                       StopReason::kBudget, StopReason::kMoveFailed, StopReason::kCancelled,
                       StopReason::kError, StopReason::kRefuted}) {
    const bool expected = r == StopReason::kTerminal || r == StopReason::kSettled;
    EXPECT_EQ(pomcp::concluded(r), expected) << pomcp::toString(r);
    EXPECT_EQ(pomcp::concluded(std::string(pomcp::toString(r))), expected) << pomcp::toString(r);
  }
  EXPECT_FALSE(pomcp::concluded(std::string("")));
  EXPECT_FALSE(pomcp::concluded(std::string("Terminal")));
}

// A world that reports the tiger on alternate sides and counts its views.
class AlternatingTigerWorld : public pomcp::EpisodeWorld<TigerObservation> {
 public:
  Cell2 agentCell() const override { return Cell2{0, 0}; }
  bool move(int, std::string*) override { return true; }
  TigerObservation observe() override {
    return TigerObservation{views++ % 2 ? kHeardRight : kHeardLeft};
  }
  int views = 0;
};

TEST(EpisodeToy, ACancelledRunStopsBeforeTheNextView) {
  Tiger tiger;  // never sure: only the budget or the cancel ends its episodes
  pomcp::Episode<Tiger> e(&tiger, options(20), 50);
  e.startFromPrior();
  AlternatingTigerWorld world;
  pomcp::runEpisode(e, world, [&] { return world.views == 3; });
  EXPECT_EQ(e.stopReason(), pomcp::StopReason::kCancelled);
  EXPECT_EQ(world.views, 3);
  EXPECT_EQ(e.steps(), 2);  // views 0, 1, 2: two moves, none after the cancel

  Tiger fresh;
  pomcp::Episode<Tiger> uncancelled(&fresh, options(20), 5);
  uncancelled.startFromPrior();
  AlternatingTigerWorld other;
  pomcp::runEpisode(uncancelled, other, [] { return false; });
  EXPECT_EQ(uncancelled.stopReason(), pomcp::StopReason::kBudget);
}

}  // namespace
}  // namespace ape
