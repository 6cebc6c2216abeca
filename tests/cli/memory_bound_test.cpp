// The memory bound holds while TetGen runs (issue 12, item 3): a run that cannot fit the bound
// exits 1 within seconds, and its peak resident memory, measured by wait4 on the child, stays
// under the bound.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

struct ChildRun {
  int exit_code = -1;  // -1: killed (ran past the time limit) or did not exit normally
  double seconds = 0;
  double peak_rss_bytes = 0;
  std::string stderr_text;
};

// Runs spacemesh with `args`, killing it after `limit_seconds`; stderr is kept in a file of
// this test's own (ctest -j runs tests side by side).
ChildRun run_spacemesh(const std::vector<std::string>& args, double limit_seconds) {
  const std::string err_path =
      std::string(MEMORY_TEST_WORK_DIR) + "/memory_bound_" + std::to_string(getpid()) + "_" +
      ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".err";
  ChildRun run;
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    if (!std::freopen(err_path.c_str(), "w", stderr)) _exit(127);
    if (!std::freopen("/dev/null", "w", stdout)) _exit(127);
    std::vector<char*> argv;
    std::string program = SPACEMESH_EXE;
    argv.push_back(program.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(program.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  struct rusage usage {};
  for (;;) {
    const pid_t done = wait4(pid, &status, WNOHANG, &usage);
    if (done == pid) break;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > limit_seconds) {
      kill(pid, SIGKILL);
      wait4(pid, &status, 0, &usage);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (WIFEXITED(status)) run.exit_code = WEXITSTATUS(status);
  run.peak_rss_bytes = static_cast<double>(usage.ru_maxrss) * 1024.0;  // Linux: kilobytes
  std::ifstream in(err_path);
  std::stringstream text;
  text << in.rdbuf();
  run.stderr_text = text.str();
  std::remove(err_path.c_str());
  return run;
}

std::string output_path(const std::string& name) {
  return std::string(MEMORY_TEST_WORK_DIR) + "/memory_bound_" + std::to_string(getpid()) + "_" +
         name + ".vtu";
}

constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;

TEST(MemoryBound, ThinShellIsRefusedBeforeMeshing) {
  // A 0.001 thick black-hole shell grew to 12 GB (4 GB with --max-memory 1G) inside TetGen.
  const std::string out = output_path("thin");
  const ChildRun run = run_spacemesh(
      {"generate", "blackhole", "--r-out", "1.001", "--max-memory", "1G", "-o", out}, 30);
  EXPECT_EQ(run.exit_code, 1) << run.stderr_text;
  EXPECT_LT(run.seconds, 30);
  EXPECT_LT(run.peak_rss_bytes, 1.0 * kGiB);
  EXPECT_NE(run.stderr_text.find("thickness 0.001"), std::string::npos) << run.stderr_text;
  EXPECT_NE(access(out.c_str(), F_OK), 0) << "no output may be written";
}

TEST(MemoryBound, RefinementPastTheBoundStopsInsideTetgen) {
  // Thick enough to pass the estimates made before meshing, but TetGen's quality bounds on a
  // 0.05 thick shell make about 10^6 tets: its point budget stops it at what 400 MiB allows.
  const std::string out = output_path("shell");
  const ChildRun run = run_spacemesh(
      {"generate", "blackhole", "--r-out", "1.05", "--max-memory", "400M", "-o", out}, 30);
  EXPECT_EQ(run.exit_code, 1) << run.stderr_text;
  EXPECT_LT(run.seconds, 30);
  EXPECT_LT(run.peak_rss_bytes, 400.0 * 1024 * 1024);
  EXPECT_NE(run.stderr_text.find("was stopped"), std::string::npos) << run.stderr_text;
  EXPECT_NE(access(out.c_str(), F_OK), 0) << "no output may be written";
  // Refinement over a second reports tets so far, the rate and the bound, as plain lines when
  // stderr is not a terminal.
  if (run.seconds < 1.5) return;
  EXPECT_NE(run.stderr_text.find("spacemesh: refining: "), std::string::npos) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("tets/s"), std::string::npos);
  EXPECT_NE(run.stderr_text.find("the memory bound 400.00 MiB allows about"), std::string::npos);
  EXPECT_EQ(run.stderr_text.find('\r'), std::string::npos) << "no carriage returns in a file";
}

TEST(MemoryBound, QuietSilencesProgress) {
  const std::string out = output_path("quiet");
  const ChildRun run = run_spacemesh(
      {"generate", "blackhole", "--r-out", "1.05", "--max-memory", "400M", "--quiet", "-o", out},
      30);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.stderr_text.find("refining"), std::string::npos) << run.stderr_text;
}

}  // namespace
