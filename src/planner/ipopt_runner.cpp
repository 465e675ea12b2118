#include "mvpc_testbed/planner/ipopt_runner.h"

#include <HSLLoader.h>
#include <dlfcn.h>
#include <unistd.h>
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "ipopt_adapter.h"

namespace mvpc::planner {
namespace {

// ---- linear solver for Ipopt's KKT systems ---------------------------------------------
// Debian's Ipopt 3.11 has only MUMPS built in, but loads HSL solvers at run time through
// its HSL loader (HSLLoader.h; 3.11 has no "hsllib" option, LSL_loadHSL takes the path).
// Our dense solver (src/planner/dense_kkt) provides MA27's entry points from
// libmvpc_dense_kkt.so next to libmvpc_planner.so (devel and install space alike). Loaded
// once per process; if that fails, MUMPS, with one warning.
bool denseKktLoaded() {
  static const bool loaded = [] {
    static const char anchor = 0;
    Dl_info self{};
    std::string why = "cannot locate libmvpc_planner.so";
    if (dladdr(&anchor, &self) != 0 && self.dli_fname != nullptr) {
      const std::string planner_lib = self.dli_fname;
      const std::string lib =
          planner_lib.substr(0, planner_lib.rfind('/') + 1) + "libmvpc_dense_kkt.so";
      char message[512] = "";
      if (LSL_loadHSL(lib.c_str(), message, sizeof message) != 0) {
        why = message;
      } else if (!LSL_isMA27available()) {
        why = lib + " has no MA27 entry points";
      } else {
        return true;
      }
    }
    std::fprintf(stderr, "mvpc planner: dense KKT solver not available (%s); using MUMPS\n",
                 why.c_str());
    return false;
  }();
  return loaded;
}

// Dense factorisation costs ~dim^3 / 3 flops, MUMPS a set-up cost that dominates small
// systems. Per Ipopt iteration on the same NLPs (bench_planner N = 10, H = 20, both solvers
// on each): dense faster up to ~300 rows (n + 2 m), even at 300-350, MUMPS faster beyond.
// (N = 5 and 50 at H = 10 stay below 200.)
constexpr int kDenseKktMaxDimension = 300;

}  // namespace

struct IpoptRunner::Application {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
};

IpoptRunner::IpoptRunner(LinearSolver linear_solver, double tolerance)
    : app_(new Application), linear_solver_(linear_solver) {
  Ipopt::OptionsList& opt = *app_->app->Options();
  // linear_solver is chosen per NLP (solve). The dense solver, behind MA27's interface,
  // needs no scaling (MC19 is not there: Ipopt would ask for it with MA27), sizes its
  // workspaces exactly and pivots by a fixed rule (no pivot tolerance to raise).
  opt.SetStringValue("linear_system_scaling", "none");
  opt.SetNumericValue("ma27_la_init_factor", 1.0);
  opt.SetNumericValue("ma27_liw_init_factor", 1.0);
  opt.SetNumericValue("ma27_pivtol", 1e-8);
  opt.SetNumericValue("ma27_pivtolmax", 1e-8);
  opt.SetIntegerValue("print_level", 0);
  opt.SetStringValue("sb", "yes");  // no banner
  opt.SetNumericValue("tol", tolerance);
  opt.SetNumericValue("acceptable_tol", 1e-4);
  opt.SetStringValue("mu_strategy", "adaptive");
  // Skip the least-squares multiplier estimate (one more factorisation per solve).
  opt.SetNumericValue("constr_mult_init_max", 0.0);
  opt.SetStringValue("hessian_approximation", "exact");
  opt.SetStringValue("fixed_variable_treatment", "make_parameter");
  // Warm starts come from the previous plan, which is feasible or nearly so: keep the
  // start close to it instead of pushing it deep into the interior.
  opt.SetNumericValue("bound_push", 1e-4);
  opt.SetNumericValue("bound_frac", 1e-4);
  opt.SetNumericValue("mu_init", 1e-2);
  opt.SetStringValue("honor_original_bounds", "yes");
  // Every option is set here: no ipopt.opt from the working directory may change them.
  const Ipopt::ApplicationReturnStatus status = app_->app->Initialize("");
  MVPC_CHECK_MSG(status == Ipopt::Solve_Succeeded, "Ipopt did not initialise");
}

IpoptRunner::~IpoptRunner() = default;

NlpResult IpoptRunner::solve(NlpProblem& problem, const std::vector<double>& start,
                             int max_iterations, double max_seconds) {
  Ipopt::IpoptApplication& app = *app_->app;
  app.Options()->SetNumericValue("max_cpu_time", max_seconds);
  app.Options()->SetIntegerValue("max_iter", max_iterations);
  // Ipopt's KKT system: a row per variable and per constraint, one more per inequality
  // (its slack); n + 2 m bounds it.
  const bool dense = linear_solver_ == LinearSolver::kDense && denseKktLoaded() &&
                     problem.variables() + 2 * problem.rows() <= kDenseKktMaxDimension;
  app.Options()->SetStringValue("linear_solver", dense ? "ma27" : "mumps");
  Ipopt::SmartPtr<IpoptAdapter> nlp = new IpoptAdapter(problem, start);
  const Ipopt::ApplicationReturnStatus status = app.OptimizeTNLP(GetRawPtr(nlp));
  NlpResult result = nlp->result();
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app.Statistics();
  result.iterations = IsValid(stats) ? stats->IterationCount() : 0;
  result.solved = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  if (!result.solved && result.status.empty()) result.status = "ipopt failed";
  return result;
}

std::string IpoptRunner::checkDerivatives(NlpProblem& problem, const std::vector<double>& start) {
  // A fresh application so the checker's options do not leak into real solves.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  const std::string log = "/tmp/mvpc_derivative_check_" + std::to_string(::getpid()) + ".txt";
  app->Options()->SetStringValue("derivative_test", "second-order");
  app->Options()->SetNumericValue("derivative_test_tol", 1e-5);
  app->Options()->SetNumericValue("derivative_test_perturbation", 1e-7);
  app->Options()->SetIntegerValue("max_iter", 0);
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("output_file", log);
  app->Options()->SetIntegerValue("file_print_level", 4);
  app->Options()->SetStringValue("sb", "yes");
  app->Initialize("");
  Ipopt::SmartPtr<IpoptAdapter> nlp = new IpoptAdapter(problem, start);
  app->OptimizeTNLP(GetRawPtr(nlp));
  app = nullptr;  // closes the output file
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  std::remove(log.c_str());
  return text.str();
}

}  // namespace mvpc::planner
