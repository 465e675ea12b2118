// Ipopt's clock, replaced. Ipopt 3.11 times each of its internal tasks (a few dozen per
// iteration) with getrusage(), and on this planner's small NLPs that system call was 15–18 %
// of all solve time (perf, bench_planner N = 5, H = 10: task_sched_runtime and getrusage).
// 3.11 has no option to turn its timing off (3.14's timing_statistics), but libipopt calls
// these functions through its PLT, so the definitions below, in libmvpc_planner (loaded
// ahead of libipopt), are the ones it uses: the monotonic clock, read in user space.
//
// CpuTime() becomes elapsed wall time, so Ipopt's max_cpu_time is a wall-clock budget —
// what a planner round with a deadline needs anyway (runNlp already sets it from the wall
// time left). SysTime() only feeds Ipopt's statistics, which the planner does not print.
#include <coin/IpUtils.hpp>

#include <chrono>

namespace Ipopt {

Number CpuTime() {
  return std::chrono::duration<Number>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Number SysTime() { return 0.0; }

}  // namespace Ipopt
