// Bad command lines for every tool in src/tools and for bench_suite: an unknown option, an option
// without its value, a non-number where a number is due, a file that does not exist and a malformed
// one from test/data/bad/. Each must end with its documented status (2: usage, 1: unusable input),
// never by a signal or a sanitizer's report, and say on stderr which argument or file (and field)
// is wrong.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string kSource = MVPC_SOURCE_DIR;
constexpr unsigned kToolSeconds = 120;  // a tool still running then has hung: SIGALRM

struct ToolCase {
  const char* name;  // gtest parameter name
  const char* tool;
  // {src}: the source tree, {tmp}: a scratch folder; also in `says`.
  std::vector<std::string> args;
  int status;        // expected exit status
  std::string says;  // stderr must contain this
};

std::ostream& operator<<(std::ostream& out, const ToolCase& c) { return out << c.name; }

std::string expand(std::string text, const fs::path& tmp) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{src}", kSource},
                                   std::pair<std::string, std::string>{"{tmp}", tmp.string()}}) {
    for (size_t at = text.find(key); at != std::string::npos; at = text.find(key, at))
      text.replace(at, key.size(), value);
  }
  return text;
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Exit {
  int raw = 0;  // waitpid's status
  std::string err;
};

// Runs the tool with exactly these arguments (no shell), stdout discarded.
Exit run(const fs::path& tool, const std::vector<std::string>& args, const fs::path& tmp) {
  std::vector<std::string> argv_text{tool.string()};
  for (const std::string& a : args) argv_text.push_back(expand(a, tmp));
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const fs::path err_file = tmp / "stderr.txt";
  const pid_t pid = fork();
  if (pid == 0) {
    if (!std::freopen("/dev/null", "w", stdout) || !std::freopen(err_file.c_str(), "w", stderr))
      _exit(127);
    alarm(kToolSeconds);  // kept across exec
    execv(argv[0], argv.data());
    _exit(127);
  }
  Exit exit;
  waitpid(pid, &exit.raw, 0);
  exit.err = slurp(err_file);
  return exit;
}

class ToolArguments : public testing::TestWithParam<ToolCase> {
 protected:
  void SetUp() override {
    tmp_ = fs::temp_directory_path() /
           ("test_tool_arguments_" + std::to_string(getpid()) + "_" + GetParam().name);
    fs::create_directories(tmp_ / "out");
  }
  void TearDown() override { fs::remove_all(tmp_); }
  fs::path tmp_;
};

TEST_P(ToolArguments, RefusedWithStatusAndReason) {
  const ToolCase& c = GetParam();
  const fs::path tool = fs::canonical("/proc/self/exe").parent_path() / c.tool;
  ASSERT_TRUE(fs::exists(tool)) << tool;
  const Exit exit = run(tool, c.args, tmp_);
  ASSERT_FALSE(WIFSIGNALED(exit.raw))
      << c.tool << " killed by signal " << WTERMSIG(exit.raw) << "\n"
      << exit.err;
  ASSERT_TRUE(WIFEXITED(exit.raw));
  EXPECT_EQ(WEXITSTATUS(exit.raw), c.status) << exit.err;
  EXPECT_NE(exit.err.find(expand(c.says, tmp_)), std::string::npos)
      << "stderr does not say '" << expand(c.says, tmp_) << "':\n"
      << exit.err;
  EXPECT_EQ(exit.err.find("Sanitizer"), std::string::npos) << exit.err;
  EXPECT_EQ(exit.err.find("runtime error:"), std::string::npos) << exit.err;
  EXPECT_TRUE(fs::is_empty(tmp_ / "out")) << "a refused run wrote output";
}

#define SRC "{src}/"
#define BAD "{src}/test/data/bad/"
const std::string kFive = SRC "config/scenarios/five_robots.yaml";
const std::string kCameras = SRC "config/sim_cameras.yaml";
const std::string kSettings = SRC "config/localiser.yaml";
const std::string kIntrinsics = SRC "calibration/overhead_intrinsics.yaml";
const std::string kTags = SRC "calibration/arena_tags.yaml";
const std::string kImage = SRC "test/data/apriltag_photos/33369213973_9d9bb4cc96_c.jpg";

// A run that names an output points it into {tmp}/out (created empty): a refused run
// leaves it empty.
const ToolCase kCases[] = {
    // describe_scenario SCENARIO.yaml
    {"describe_unknown_option",
     "describe_scenario",
     {"--verbose", kFive},
     2,
     "unknown option --verbose"},
    {"describe_two_scenarios",
     "describe_scenario",
     {kFive, kFive},
     2,
     "more than one scenario given"},
    {"describe_missing_file",
     "describe_scenario",
     {BAD "no_such.yaml"},
     1,
     BAD "no_such.yaml: (file): cannot be opened"},
    {"describe_head_on_swap",
     "describe_scenario",
     {BAD "scenario_head_on_swap.yaml"},
     1,
     "1 pair(s) of robots cannot pass each other"},
    {"describe_malformed_file",
     "describe_scenario",
     {BAD "scenario_nan_s_max.yaml"},
     1,
     BAD "scenario_nan_s_max.yaml: limits.s_max: must be finite"},
    // generate_scenario --robots N ...
    {"generate_unknown_option",
     "generate_scenario",
     {"--robots", "3", "--bogus", "1"},
     2,
     "unknown option --bogus"},
    {"generate_missing_value", "generate_scenario", {"--robots"}, 2, "--robots needs a value"},
    {"generate_not_a_number",
     "generate_scenario",
     {"--robots", "five"},
     2,
     "--robots expects an integer, got 'five'"},
    {"generate_beyond_int",
     "generate_scenario",
     {"--robots", "4294967299"},
     2,
     "--robots expects an integer, got '4294967299'"},
    {"generate_beyond_long",
     "generate_scenario",
     {"--seed", "99999999999999999999999"},
     2,
     "--seed expects an integer"},
    {"generate_out_of_range",
     "generate_scenario",
     {"--robots", "0"},
     1,
     "robots: must be in [1, 100]"},
    {"generate_unknown_layout",
     "generate_scenario",
     {"--robots", "3", "--layout", "spiral"},
     2,
     "--layout expects one of tiles, row_shuffle, lane_grid, circle, corridor, corridor_oneway"},
    {"generate_loop_not_tiles",
     "generate_scenario",
     {"--robots", "3", "--layout", "circle", "--loop"},
     1,
     "loop: only the tiles layout has closed paths"},
    {"generate_unwritable_out",
     "generate_scenario",
     {"--robots", "3", "--out", "{tmp}/no/x.yaml"},
     1,
     "cannot write {tmp}/no/x.yaml"},
    // plan_scenario SCENARIO.yaml ...
    {"plan_unknown_option",
     "plan_scenario",
     {kFive, "--horizon", "3"},
     2,
     "unknown option --horizon"},
    {"plan_missing_value", "plan_scenario", {kFive, "--n-conn"}, 2, "--n-conn needs a value"},
    {"plan_not_a_number",
     "plan_scenario",
     {kFive, "--max-steps", "ten"},
     2,
     "--max-steps expects a non-negative integer, got 'ten'"},
    {"plan_order_beyond_int",
     "plan_scenario",
     {kFive, "--order", "4294967297,2,3,4,5"},
     2,
     "--order: '4294967297' is not a robot id"},
    {"plan_unknown_round",
     "plan_scenario",
     {kFive, "--round", "chain"},
     2,
     "--round 'chain': expected sequential"},
    {"plan_missing_file",
     "plan_scenario",
     {BAD "no_such.yaml"},
     1,
     BAD "no_such.yaml: (file): cannot be opened"},
    {"plan_unwritable_json",
     "plan_scenario",
     {kFive, "--max-steps", "1", "--quiet", "--json", "{tmp}/no/summary.json"},
     1,
     "cannot write {tmp}/no/summary.json"},
    {"plan_head_on_swap",
     "plan_scenario",
     {BAD "scenario_head_on_swap.yaml"},
     1,
     BAD "scenario_head_on_swap.yaml: robots[id=1], robots[id=2]: robot 1 and robot 2 cannot "
         "pass each other"},
    {"plan_malformed_file",
     "plan_scenario",
     {BAD "scenario_duplicate_robot_id.yaml"},
     1,
     BAD "scenario_duplicate_robot_id.yaml: robots[2].id: duplicate robot id 2"},
    // render_footage SCENARIO.yaml --cameras CAMERAS.yaml --out RUN.bag ...
    {"render_unknown_option",
     "render_footage",
     {kFive, "--cameras", kCameras, "--out", "{tmp}/out/r.bag", "--frames", "3"},
     2,
     "unknown option --frames"},
    {"render_missing_value",
     "render_footage",
     {kFive, "--cameras", kCameras, "--out", "{tmp}/out/r.bag", "--fps"},
     2,
     "--fps needs a value"},
    {"render_not_a_number",
     "render_footage",
     {kFive, "--cameras", kCameras, "--out", "{tmp}/out/r.bag", "--seconds", "4s"},
     2,
     "--seconds expects a positive number, got '4s'"},
    {"render_missing_cameras",
     "render_footage",
     {kFive, "--cameras", BAD "no_such_cameras.yaml", "--out", "{tmp}/out/r.bag"},
     1,
     BAD "no_such_cameras.yaml: (file): cannot be opened"},
    {"render_malformed_cameras",
     "render_footage",
     {kFive, "--cameras", BAD "settings_cameras_bad_transport.yaml", "--out", "{tmp}/out/r.bag"},
     1,
     BAD "settings_cameras_bad_transport.yaml: cameras[0].transport:"},
    {"render_malformed_scenario",
     "render_footage",
     {BAD "scenario_missing_arena.yaml", "--cameras", kCameras, "--out", "{tmp}/out/r.bag"},
     1,
     BAD "scenario_missing_arena.yaml: arena: missing"},
    // localise_frames --scenario --cameras --settings (--bag | --video | --images) ...
    {"localise_unknown_option",
     "localise_frames",
     {"--scenario", kFive, "--cameras", kCameras, "--settings", kSettings, "--bag", "{tmp}/run.bag",
      "--rate", "5"},
     2,
     "unknown option --rate"},
    {"localise_missing_value",
     "localise_frames",
     {"--scenario", kFive, "--cameras", kCameras, "--settings", kSettings, "--bag"},
     2,
     "--bag needs a value"},
    {"localise_unknown_camera",
     "localise_frames",
     {"--scenario", kFive, "--cameras", kCameras, "--settings", kSettings, "--images", "{tmp}",
      "--camera", "ceiling"},
     1,
     "--camera ceiling is not in the camera list"},
    {"localise_missing_bag",
     "localise_frames",
     {"--scenario", kFive, "--cameras", kCameras, "--settings", kSettings, "--bag",
      "{tmp}/no_such.bag"},
     1,
     "{tmp}/no_such.bag"},
    {"localise_malformed_settings",
     "localise_frames",
     {"--scenario", kFive, "--cameras", kCameras, "--settings",
      BAD "settings_localiser_decimation_zero.yaml", "--bag", "{tmp}/no_such.bag"},
     1,
     BAD "settings_localiser_decimation_zero.yaml: detector.decimation: 0 is outside"},
    {"localise_malformed_cameras",
     "localise_frames",
     {"--scenario", kFive, "--cameras", BAD "settings_cameras_duplicate_name.yaml", "--settings",
      kSettings, "--bag", "{tmp}/no_such.bag"},
     1,
     BAD "settings_cameras_duplicate_name.yaml: cameras[1].name:"},
    // calibrate_arena --intrinsics FILE --tags FILE --out FILE IMAGE...
    {"calibrate_unknown_option",
     "calibrate_arena",
     {"--intrinsics", kIntrinsics, "--tags", kTags, "--out", "{tmp}/out/e.yaml", "--tag-size",
      "0.1", kImage},
     2,
     "unknown option --tag-size"},
    {"calibrate_missing_value",
     "calibrate_arena",
     {"--intrinsics", kIntrinsics, "--tags", kTags, "--out", "{tmp}/out/e.yaml", kImage,
      "--max-rms"},
     2,
     "--max-rms needs a value"},
    {"calibrate_not_a_number",
     "calibrate_arena",
     {"--intrinsics", kIntrinsics, "--tags", kTags, "--out", "{tmp}/out/e.yaml", "--min-tags",
      "two", kImage},
     2,
     "--min-tags expects an integer >= 2, got 'two'"},
    {"calibrate_missing_intrinsics",
     "calibrate_arena",
     {"--intrinsics", BAD "no_such.yaml", "--tags", kTags, "--out", "{tmp}/out/e.yaml", kImage},
     1,
     BAD "no_such.yaml: (file): cannot be opened"},
    {"calibrate_malformed_intrinsics",
     "calibrate_arena",
     {"--intrinsics", BAD "calibration_intrinsics_fx_zero.yaml", "--tags", kTags, "--out",
      "{tmp}/out/e.yaml", kImage},
     1,
     BAD "calibration_intrinsics_fx_zero.yaml: camera_matrix.data: fx"},
    {"calibrate_malformed_tags",
     "calibrate_arena",
     {"--intrinsics", kIntrinsics, "--tags", BAD "calibration_tags_duplicate_id.yaml", "--out",
      "{tmp}/out/e.yaml", kImage},
     1,
     BAD "calibration_tags_duplicate_id.yaml: tags[2].id: duplicate tag id 100"},
    {"calibrate_not_an_image",
     "calibrate_arena",
     {"--intrinsics", kIntrinsics, "--tags", kTags, "--out", "{tmp}/out/e.yaml",
      BAD "scenario_not_yaml.yaml"},
     1,
     BAD "scenario_not_yaml.yaml: cannot be read as an image"},
    // rmse_report RUN.bag ...
    {"report_unknown_option",
     "rmse_report",
     {"{tmp}/run.bag", "--plots"},
     2,
     "unknown option --plots"},
    {"report_missing_value", "rmse_report", {"{tmp}/run.bag", "--to"}, 2, "--to needs a value"},
    {"report_not_a_number",
     "rmse_report",
     {"{tmp}/run.bag", "--from", "soon"},
     2,
     "--from expects seconds after the epoch, got 'soon'"},
    {"report_negative_tolerance",
     "rmse_report",
     {"{tmp}/run.bag", "--tolerance", "-0.05"},
     2,
     "--tolerance expects metres >= 0, got '-0.05'"},
    {"report_bad_choice",
     "rmse_report",
     {"{tmp}/run.bag", "--actual", "truth"},
     2,
     "--actual expects pose or ground_truth, got 'truth'"},
    {"report_missing_bag",
     "rmse_report",
     {"{tmp}/no_such.bag", "--out", "{tmp}/out"},
     1,
     "{tmp}/no_such.bag: no such file"},
    {"report_malformed_bag",
     "rmse_report",
     {BAD "scenario_not_yaml.yaml", "--out", "{tmp}/out", "--no-plots"},
     1,
     BAD "scenario_not_yaml.yaml: This does not appear to be a bag file"},
    // bench_suite [DIR] [--generate COUNT ...]: every documented option is parsed.
    {"suite_unknown_option",
     "bench_suite",
     {"--generate", "1", "--stall"},
     2,
     "unknown option --stall"},
    {"suite_stall_steps_not_a_number",
     "bench_suite",
     {"--generate", "1", "--stall-steps", "x"},
     2,
     "--stall-steps expects a non-negative integer, got 'x'"},
    {"suite_max_steps_zero",
     "bench_suite",
     {"--generate", "1", "--max-steps", "0"},
     2,
     "--max-steps expects a positive integer, got '0'"},
    {"suite_order_unknown",
     "bench_suite",
     {"--generate", "1", "--order", "alphabetical"},
     2,
     "--order 'alphabetical': expected one of"},
};

}  // namespace

INSTANTIATE_TEST_SUITE_P(EveryTool, ToolArguments, testing::ValuesIn(kCases),
                         [](const testing::TestParamInfo<ToolCase>& info) {
                           return std::string(info.param.name);
                         });
