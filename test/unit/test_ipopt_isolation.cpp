// Only planning processes load Ipopt (DESIGN.md): every ELF executable the build made is run
// through ldd — everything it loads, libraries of libraries included, not only what it
// lists itself (readelf -d would miss a dependency one library down) — and any that loads
// libipopt without being a planning process fails the test, named with the chain's cause.
//
// The folder defaults to this build's executables; MVPC_EXECUTABLE_DIR points it at another
// build's (e.g. an older commit's, to show what the test catches).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// The processes that plan, and why each may load Ipopt. Test binaries of the planner
// module are named test_planner*.
const std::map<std::string, std::string> kPlanningProcesses = {
    {"planner_node", "the live planner"},
    {"plan_scenario", "the offline full-scenario solve"},
    {"bench_planner", "the planner's benchmark"},
    {"bench_suite", "plans the shared-arena suite"},
    {"suite_reference", "plans the suite's references for their upper bounds"},
    {"bench_follower", "solves each scenario offline for the plans it follows"},
    {"render_footage", "solves the scenario offline for the motion it renders"},
    {"test_live_settings", "checks the planner's live-tuning fields against cfg/Planner.cfg"},
};

bool isPlanningProcess(const std::string& name) {
  return kPlanningProcesses.count(name) > 0 || name.rfind("test_planner", 0) == 0;
}

bool isElfExecutable(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return false;
  const fs::perms p = fs::status(file, ec).permissions();
  if ((p & fs::perms::owner_exec) == fs::perms::none) return false;
  std::ifstream in(file, std::ios::binary);
  std::array<char, 4> magic{};
  in.read(magic.data(), magic.size());
  return in.gcount() == 4 && magic == std::array<char, 4>{'\x7f', 'E', 'L', 'F'};
}

// ldd's output for `file` (every library the loader maps); ok false when ldd failed.
std::string lddOf(const fs::path& file, bool* ok) {
  const std::string command = "ldd '" + file.string() + "' 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  if (pipe == nullptr) {
    *ok = false;
    return out;
  }
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) out += buffer.data();
  const int status = pclose(pipe);
  *ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return out;
}

fs::path executableDir() {
  const char* override_dir = std::getenv("MVPC_EXECUTABLE_DIR");
  return override_dir != nullptr && *override_dir != '\0' ? fs::path(override_dir)
                                                          : fs::path(MVPC_EXECUTABLE_DIR);
}

TEST(IpoptIsolation, OnlyPlanningProcessesLoadIpopt) {
  const fs::path dir = executableDir();
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  const std::regex ipopt(R"(libipopt[^ ]*)");
  const std::regex project_lib(R"(libmvpc_[a-z_]+\.so)");
  int checked = 0, planning = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    if (!isElfExecutable(entry.path())) continue;
    const std::string name = entry.path().filename().string();
    bool ok = false;
    const std::string loaded = lddOf(entry.path(), &ok);
    ASSERT_TRUE(ok) << "ldd failed on " << entry.path() << ":\n" << loaded;
    ++checked;
    const bool loads_ipopt = std::regex_search(loaded, ipopt);
    if (isPlanningProcess(name)) {
      planning += loads_ipopt;
      continue;
    }
    if (!loads_ipopt) continue;
    std::set<std::string> ours;  // ldd names each twice ("libx.so => /path/libx.so")
    for (std::sregex_iterator it(loaded.begin(), loaded.end(), project_lib), end; it != end; ++it)
      ours.insert(it->str());
    std::string listed;
    for (const std::string& lib : ours) listed += " " + lib;
    ADD_FAILURE() << name << " is not a planning process but loads Ipopt; the project's "
                  << "libraries it loads:" << listed;
  }
  // A folder without the executables would pass vacuously.
  EXPECT_GE(checked, 15) << "executables found in " << dir;
  EXPECT_GE(planning, 3) << "planning processes that load Ipopt (planner_node, plan_scenario, "
                            "bench_planner): the check would not see libipopt";
}

}  // namespace
