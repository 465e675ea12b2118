// The rostest checkers' end of a recorded run (record.launch): stop the recorder, find the
// finished bag, and run rmse_report on it.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

// The newest <dir>/<prefix>*.bag written after `since` (a finished recording); "" if none.
inline std::string newestBag(const std::string& dir, const std::string& prefix,
                             std::filesystem::file_time_type since) {
  std::string best;
  std::filesystem::file_time_type best_time = since;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || entry.path().extension() != ".bag") continue;
    if (entry.last_write_time() > best_time) {
      best_time = entry.last_write_time();
      best = entry.path().string();
    }
  }
  return best;
}

// Stops the recorder /record (rosbag closes the bag on SIGINT) and waits up to 10 s for the
// bag it wrote after `since`; "" if the kill failed or no bag came.
inline std::string stopRecording(const std::string& dir, const std::string& prefix,
                                 std::filesystem::file_time_type since) {
  if (std::system("rosnode kill /record > /dev/null 2>&1") != 0) return "";
  std::string bag;
  for (int i = 0; i < 200 && bag.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    bag = newestBag(dir, prefix, since);
  }
  return bag;
}

struct ReportRun {
  std::string command;
  int status = -1;         // rmse_report's exit status
  nlohmann::json summary;  // its summary.json (null if it wrote none)
};

// rmse_report (built beside this checker) on `bag` with `options`, into a scratch
// directory that is removed afterwards.
inline ReportRun runRmseReport(const std::string& bag, const std::string& options) {
  namespace fs = std::filesystem;
  const fs::path out =
      fs::temp_directory_path() / ("rmse_report_check_" + std::to_string(getpid()));
  const std::string tool = (fs::canonical("/proc/self/exe").parent_path() / "rmse_report").string();
  ReportRun run;
  run.command =
      tool + " " + bag + " " + options + " --no-plots --out " + out.string() + " > /dev/null 2>&1";
  const int raw = std::system(run.command.c_str());
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(out / "summary.json");
  if (in) run.summary = nlohmann::json::parse(in, nullptr, false);
  fs::remove_all(out);
  return run;
}
