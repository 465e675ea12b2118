// A certified full-mission reference: a lower bound on the least completion time any
// planner can reach on a scenario (the time the last robot arrives, as eval::audit and
// bench_suite report it), from a MILP solved with Cbc, and its record beside an upper
// bound from an audited plan. The argument for soundness: docs/reference.md.
//
// The MILP is a RELAXATION of the planner's model over the whole mission (DESIGN.md, "The
// problem, exactly"), on T steps of the same dt: every motion the model admits, with T at
// least its completion in steps, is a feasible point, so Cbc's best bound (not its
// incumbent) is a lower bound, also when Cbc stops at its time limit.
// - Per robot and step: arc length u(k) and speed s(k), the trapezoidal step, 0 <= s <=
//   s_max, a_min dt <= s(k) - s(k-1) <= a_max dt, 0 <= u <= U, the start state.
// - Dropped (each drop only enlarges the feasible set): the turn-rate cap, connectivity
//   (n_conn and the links), the plans' end at rest within a horizon.
// - Completion: binaries w(k) = "not every robot arrived by step k", non-increasing, with
//   w(k) = 0 forcing every robot within arrival_tolerance of its goal at speed <=
//   arrival_tolerance (the audit's arrival rule); the objective sum_k w(k) is the
//   completion in steps. Robots that have arrived stay at rest at their goals (the model's
//   rule), and the goals are safe, so a motion stays feasible after its completion.
// - Pair safety: the pair's coordination diagram for d_safe (the audit's distance, below
//   the enforced one: a smaller blocked set), whose grid cells marked blocked are blocked
//   at every point (coordination_diagram.h). A motion keeps d_safe at every instant (4.13*),
//   so its continuous monotone curve (u_i(t), u_j(t)) passes each connected blocked region
//   wholly on one side: one order binary per region. For a blocked point (a, b) on the
//   region's lower-right frontier, "i first" implies u_j(k) >= b => u_i(k) >= a at every
//   step; on the upper-left frontier, "j first" implies u_i(k) >= a => u_j(k) >= b. The
//   implications go through monotone threshold binaries z(k) = [u(k) >= theta].
// - Subsets: the same MILP over two robots only (the others and their constraints dropped)
//   bounds the fleet too. Every interacting pair is solved alone first; the largest of
//   their bounds is fixed into the fleet's MILP (w(k) = 1 below it).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mvpc_testbed/eval/audit.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::eval {

struct ReferenceSettings {
  double time_limit = 60.0;  // s of wall time for Cbc; the bound holds when it stops there
  // s for each interacting pair's own MILP, solved first (a pair alone is a relaxation too)
  double pair_time_limit = 5.0;
  // Blocked points sampled on each frontier of each blocked region, about
  // frontier_spacing apart along it, at most frontier_points: more tighten the bound and
  // cost threshold binaries.
  int frontier_points = 4;
  double frontier_spacing = 0.0;    // m
  double arrival_tolerance = 1e-3;  // m and m/s, as AuditSettings::arrival_tolerance
  double safety_tolerance = 1e-6;   // m below d_safe, as AuditSettings::tolerance
};

struct ReferenceLowerBound {
  double time = 0.0;       // s: certified, steps dt
  long steps = 0;          // Cbc's best bound, rounded up (the objective is integral)
  long horizon_steps = 0;  // T
  bool proven = false;     // Cbc closed the gap: steps is the relaxation's optimum
  // The relaxation's best solution in steps (not a feasible plan: connectivity and the
  // turn cap are dropped), -1 when Cbc found none.
  long incumbent_steps = -1;
  // Its motion up to incumbent_steps, per robot in scenario order: a candidate plan for
  // the upper bound once eval::audit passes it (connectivity, the turn cap and safety
  // between the sampled points were not part of the MILP).
  std::vector<ExecutedTrajectory> incumbent;
  long solo_steps = 0;   // the solo lower bound (lower_bound.h), fixed into the MILP
  long pair_steps = 0;   // the largest bound of a pair alone (>= solo), fixed into the fleet's
  double seconds = 0.0;  // wall time, model building included
  int regions = 0;       // blocked regions modelled (over every pair)
  int binaries = 0, columns = 0, rows = 0;
};

// The bound for a scenario of open-path robots (throws std::invalid_argument on a loop),
// over horizon_steps steps. Valid for any horizon: if the true optimum exceeds it, the
// bound is at most the horizon (or horizon + 1 when Cbc proves the MILP infeasible).
ReferenceLowerBound referenceLowerBound(const scenario::Scenario& scenario, long horizon_steps,
                                        const ReferenceSettings& settings = ReferenceSettings());

// One suite instance's stored reference (config/scenarios/suite/references.json).
struct StoredReference {
  std::string name;  // the file's stem
  int robots = 0, n_conn = 0;
  double lower = 0.0;           // s, certified
  std::optional<double> upper;  // s, an audited plan's completion; none when none passed
  std::string upper_source;     // which plan
  bool proven = false;          // the MILP closed (lower is its optimum)
  double lower_seconds = 0.0;   // s, the MILP
  double upper_seconds = 0.0;   // s, the plan and its audit
  long horizon_steps = 0;
  double solo = 0.0;  // s, the solo lower bound
  // Relative gap (upper - lower) / upper; none without an upper bound.
  std::optional<double> gap() const;
};

// Instances by name; throws std::runtime_error naming the file on a missing file or a
// malformed entry.
std::map<std::string, StoredReference> readReferences(const std::string& path);
void writeReferences(const std::string& path, const std::map<std::string, StoredReference>& refs,
                     const ReferenceSettings& settings);

}  // namespace mvpc::eval
