// Branch-and-bound over a scripted oracle: which relaxations it asks for, in which order,
// from which warm start, what it rounds them to, what it prunes and which incumbent it
// keeps — every expectation worked out by hand from the scripted relaxations, no Ipopt.
#include <gtest/gtest.h>

#include <map>
#include <utility>
#include <vector>

#include "mvpc_testbed/planner/branch_and_bound.h"

using namespace mvpc::planner;

namespace {

constexpr int kHorizon = 2;

// A scripted relaxation: its objective and C values (x = speeds, then binaries); or none.
struct Scripted {
  bool feasible = true;
  double objective = 0.0;
  std::vector<double> binaries;
  std::vector<double> speeds = {0.0, 0.0};
};

const Scripted kInfeasible{false, 0.0, {}, {}};

class ScriptedOracle : public RelaxationOracle {
 public:
  std::map<Node, Scripted> relaxations;
  std::map<Links, Scripted> fixed;
  int nodes_with_time = 1000;  // relaxations before the budget is spent

  std::vector<Node> relaxed_nodes;
  std::vector<std::vector<double>> relax_warm;
  std::vector<Links> fixed_links;
  std::vector<std::vector<double>> fix_warm;

  bool timeLeft() const override {
    return static_cast<int>(relaxed_nodes.size()) < nodes_with_time;
  }
  bool relax(const Node& node, const std::vector<double>& warm, NlpResult* out) override {
    relaxed_nodes.push_back(node);
    relax_warm.push_back(warm);
    return answer(relaxations, node, out);
  }
  bool fixLinks(const Links& links, const std::vector<double>& warm, NlpResult* out) override {
    fixed_links.push_back(links);
    fix_warm.push_back(warm);
    return answer(fixed, links, out);
  }

 private:
  template <class Key>
  static bool answer(const std::map<Key, Scripted>& script, const Key& key, NlpResult* out) {
    const auto it = script.find(key);
    if (it == script.end()) {
      ADD_FAILURE() << "an NLP the test did not script";
      return false;
    }
    const Scripted& s = it->second;
    if (!s.feasible) return false;
    out->objective = s.objective;
    out->x = s.speeds;
    out->x.insert(out->x.end(), s.binaries.begin(), s.binaries.end());
    out->solved = true;
    return true;
  }
};

// Binaries: C_7(1), C_8(1), C_7(2); one robot needed at each step.
const std::vector<Binary> kBinaries = {{1, 0, 7}, {1, 1, 8}, {2, 0, 7}};
const std::vector<LinkCountRow> kRows = {{{0, 1}, 1.0}, {{2}, 1.0}};
const Links kNone = {{}, {}};
const std::vector<double> kWarm = {0.1, 0.2};
const Node kRoot = {-1, -1, -1};

BranchAndBoundResult run(ScriptedOracle& oracle, int max_nodes = 40, double gap = 1e-3) {
  return branchAndBound(kHorizon, kNone, kBinaries, kRows, kWarm, max_nodes, gap, oracle);
}

}  // namespace

// An integral root: rounded to its own choices (C_8(1) = 0 is not taken), polished once, done.
TEST(BranchAndBound, IntegralRootIsTheAnswer) {
  ScriptedOracle oracle;
  oracle.relaxations[kRoot] = {true, 5.0, {1.0, 0.0, 1.0}};
  const Links links = {{7}, {7}};
  oracle.fixed[links] = {true, 5.0, {}};
  const BranchAndBoundResult r = run(oracle);
  EXPECT_TRUE(r.found);
  EXPECT_EQ(r.nodes, 1);
  EXPECT_EQ(r.links, links);
  EXPECT_EQ(r.best.objective, 5.0);
  EXPECT_EQ(oracle.fixed_links.size(), 1u);
  EXPECT_EQ(oracle.relax_warm.front(), kWarm);
}

// Root C = (.5, .5, .9), objective 3: rounding takes both halves at step 1 (.5 is not
// below one half) and C_7(2); polished: 4, the first incumbent. The most fractional binary
// is C_7(1) (the first of the two at .5): its C = 1 branch first — integral (1, 0, 1) at
// 3.5, polished to 3.5, the new incumbent — then C = 0 at 3.6, pruned by the bound before
// any polish. Every relaxation after the root starts from the last one's speeds.
TEST(BranchAndBound, BranchesOneFirstAndPrunesByTheBound) {
  ScriptedOracle oracle;
  oracle.relaxations[kRoot] = {true, 3.0, {0.5, 0.5, 0.9}, {0.11, 0.12}};
  oracle.relaxations[{1, -1, -1}] = {true, 3.5, {1.0, 0.0, 1.0}, {0.21, 0.22}};
  oracle.relaxations[{0, -1, -1}] = {true, 3.6, {0.0, 1.0, 1.0}, {0.31, 0.32}};
  oracle.fixed[{{7, 8}, {7}}] = {true, 4.0, {}};
  oracle.fixed[{{7}, {7}}] = {true, 3.5, {}};
  const BranchAndBoundResult r = run(oracle);
  EXPECT_TRUE(r.found);
  EXPECT_EQ(r.nodes, 3);
  EXPECT_EQ(r.links, (Links{{7}, {7}}));
  EXPECT_EQ(r.best.objective, 3.5);
  EXPECT_EQ(oracle.relaxed_nodes, (std::vector<Node>{kRoot, {1, -1, -1}, {0, -1, -1}}));
  EXPECT_EQ(oracle.fixed_links, (std::vector<Links>{{{7, 8}, {7}}, {{7}, {7}}}));
  EXPECT_EQ(oracle.relax_warm,
            (std::vector<std::vector<double>>{kWarm, {0.11, 0.12}, {0.21, 0.22}}));
  EXPECT_EQ(oracle.fix_warm, (std::vector<std::vector<double>>{{0.11, 0.12}, {0.21, 0.22}}));
}

// A worse polish does not replace the incumbent, and an infeasible relaxation is pruned.
TEST(BranchAndBound, KeepsTheBestIncumbentAndPrunesInfeasibleNodes) {
  ScriptedOracle oracle;
  oracle.relaxations[kRoot] = {true, 1.0, {0.4, 0.0, 0.7}};  // branch on C_7(1) (.4)
  oracle.relaxations[{1, -1, -1}] = kInfeasible;
  oracle.relaxations[{0, -1, -1}] = {true, 1.5, {0.0, 0.6, 1.0}};  // then on C_8(1)
  oracle.relaxations[{0, 1, -1}] = {true, 1.7, {0.0, 1.0, 1.0}};
  oracle.relaxations[{0, 0, -1}] = kInfeasible;
  // Root: step 1 takes C_7(1) (largest, .4), step 2 C_7(2).
  oracle.fixed[{{7}, {7}}] = {true, 2.0, {}};
  // C_7(1) = 0: step 1 takes C_8(1) (.6, and the largest) -> 1.9 improves; its C = 1 child
  // rounds the same and polishes to 1.9 again: not strictly better, the incumbent stays.
  oracle.fixed[{{8}, {7}}] = {true, 1.9, {}};
  const BranchAndBoundResult r = run(oracle);
  EXPECT_TRUE(r.found);
  EXPECT_EQ(r.nodes, 5);
  EXPECT_EQ(r.links, (Links{{8}, {7}}));
  EXPECT_EQ(r.best.objective, 1.9);
  EXPECT_EQ(oracle.relaxed_nodes,
            (std::vector<Node>{kRoot, {1, -1, -1}, {0, -1, -1}, {0, 1, -1}, {0, 0, -1}}));
  EXPECT_EQ(oracle.fixed_links.size(), 3u);
}

// A relaxation within `gap` of the incumbent is not branched on.
TEST(BranchAndBound, StopsWithinTheGap) {
  ScriptedOracle oracle;
  oracle.relaxations[kRoot] = {true, 3.9995, {0.5, 0.3, 1.0}};
  oracle.fixed[{{7}, {7}}] = {true, 4.0, {}};
  BranchAndBoundResult r = run(oracle, 40, 1e-3);
  EXPECT_TRUE(r.found);
  EXPECT_EQ(r.nodes, 1);
  // With a gap of 1e-4 the same root is branched on.
  ScriptedOracle tighter = oracle;
  tighter.relaxations[{1, -1, -1}] = kInfeasible;
  tighter.relaxations[{0, -1, -1}] = kInfeasible;
  r = run(tighter, 40, 1e-4);
  EXPECT_EQ(r.nodes, 3);
  EXPECT_EQ(r.best.objective, 4.0);
}

// The node limit and the time budget end the search; nothing found is reported so.
TEST(BranchAndBound, NodeLimitAndTimeBudgetStopTheSearch) {
  ScriptedOracle oracle;
  oracle.relaxations[kRoot] = {true, 1.0, {0.5, 0.2, 0.6}};
  oracle.relaxations[{1, -1, -1}] = {true, 1.2, {1.0, 0.0, 0.6}};
  oracle.fixed[{{7}, {7}}] = kInfeasible;
  BranchAndBoundResult r = run(oracle, 2);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.nodes, 2);
  EXPECT_EQ(oracle.relaxed_nodes, (std::vector<Node>{kRoot, {1, -1, -1}}));

  ScriptedOracle out_of_time;
  out_of_time.nodes_with_time = 0;
  r = run(out_of_time);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.nodes, 0);
  EXPECT_TRUE(out_of_time.fixed_links.empty());
}

// No binary left: the fixed links alone are solved, no node explored.
TEST(BranchAndBound, NoBinariesSolvesTheFixedLinks) {
  ScriptedOracle oracle;
  const Links must = {{3}, {3}};
  oracle.fixed[must] = {true, 2.5, {}};
  const BranchAndBoundResult r = branchAndBound(kHorizon, must, {}, {}, kWarm, 40, 1e-3, oracle);
  EXPECT_TRUE(r.found);
  EXPECT_EQ(r.nodes, 0);
  EXPECT_EQ(r.links, must);
  EXPECT_TRUE(oracle.relaxed_nodes.empty());
  EXPECT_EQ(oracle.fix_warm, (std::vector<std::vector<double>>{kWarm}));
}
