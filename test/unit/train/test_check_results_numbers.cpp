// scripts/check_results_numbers.py on READMEs and results folders written here: it reads
// the first Markdown table with a "model" column, finds every one-decimal number of a row
// in that row's docs/results/<model>/*.txt (a "k" number among their "N env steps"),
// and fails naming the number and the row when one is missing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cemrl/env/env_config.h"
#include "run_command.h"

namespace cemrl {
namespace {

namespace fs = std::filesystem;

struct Fixture {
  fs::path dir;
  explicit Fixture(const std::string& name) : dir(testing::TempDir() + name) {
    fs::remove_all(dir);
    fs::create_directories(dir / "results" / "walker");
    fs::create_directories(dir / "results" / "cheetah_vel");
    write("results/cheetah_vel/eval_fixed_more.txt",
          "checkpoint w/model.ckpt (version 81, 259200 env steps, epoch 81)\n"
          "as configured (none)         mean return     -87.1\n"
          "  velocity error after settling 0.049 m/s; 99.6% of the ticks after settling\n");
    write("results/cheetah_vel/released.txt", "-352.0 at step 200000 (200k)\n-22.7 at step 1\n");
    write("results/walker/eval_switch_more.txt",
          "as configured (none)         mean return    1430.6\n  speeds 0.4 to 1.5\n");
  }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
  }
  // The check on README `readme`; sets status to the script's exit status.
  std::string check(const std::string& readme, int& status) const {
    write("README.md", readme);
    const std::string cmd = "/usr/bin/python3 " + packageDir() +
                            "/scripts/check_results_numbers.py --readme " +
                            (dir / "README.md").string() + " --results " +
                            (dir / "results").string() + " 2>&1";
    const std::string out = runCommand(cmd, status);
    status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return out;
  }
};

// A table without a "model" column first: it is not the results table.
const std::string kIntro =
    "# pkg\n\n| config | steps |\n|---|---|\n| a | 12.5 |\n\n"
    "```\n| model | x |\n|---|---|\n| cheetah_vel | 55.5 |\n```\n\n";

TEST(CheckResultsNumbers, PassesWhenEveryOneDecimalNumberIsInTheRowsFiles) {
  const Fixture f("cemrl_check_numbers_pass");
  int status = 0;
  const std::string out = f.check(
      kIntro +
          "| model | env steps | fixed | released | tracking |\n|---|---|---|---|---|\n"
          "| `cheetah_vel` (the demo) | 259.2k (epoch 81) | **-87.1** | -352 at 200k, -22.7 at 1M "
          "| 0.05 m/s, 99.6 % held, [page](docs/runs/x_1.5k/README.md) |\n"
          "| `walker` | 392k | 1430.6 | - | 0.4-1.5 m/s, 1.25 m/s off |\n\n"
          "| model | later table |\n|---|---|\n| walker | 999.9 |\n",
      status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("all 7 one-decimal numbers"), std::string::npos) << out;
}

TEST(CheckResultsNumbers, NamesTheNumberAndTheRowThatHaveNoFile) {
  const Fixture f("cemrl_check_numbers_fail");
  int status = 0;
  const std::string table = "| model | fixed | steps |\n|---|---|---|\n";
  std::string out = f.check(kIntro + table + "| `walker` | 1385.9 | 392k |\n", status);
  EXPECT_EQ(status, 1) << out;
  EXPECT_NE(out.find("README.md:15: 1385.9 (row walker) is in no"), std::string::npos) << out;

  // The sign counts: 87.1 is not -87.1.
  f.write("results/walker/eval_fixed_more.txt", "mean return 87.1\n");
  out = f.check(table + "| walker | -87.1 | 1 |\n", status);
  EXPECT_EQ(status, 1) << out;
  EXPECT_NE(out.find("-87.1 (row walker)"), std::string::npos) << out;

  // Env steps in thousands: 259.2k is 259200, not 259300.
  out = f.check(table + "| cheetah_vel | -87.1 | 259.3k |\n", status);
  EXPECT_EQ(status, 1) << out;
  EXPECT_NE(out.find("259.3k env steps (row cheetah_vel)"), std::string::npos) << out;

  // Another model's file does not count: 1430.6 is walker's.
  out = f.check(table + "| cheetah_vel | 1430.6 | 1 |\n", status);
  EXPECT_EQ(status, 1) << out;

  // A row whose model has no folder: every number of it lacks a file.
  out = f.check(table + "| hopper | 1259.0 | 1 |\n| walker | 1430.6 | 1 |\n", status);
  EXPECT_EQ(status, 1) << out;
  EXPECT_NE(out.find("row 'hopper' names no model with a folder"), std::string::npos) << out;
}

TEST(CheckResultsNumbers, WithoutAModelTableSaysSo) {
  const Fixture f("cemrl_check_numbers_none");
  int status = 0;
  const std::string out = f.check("# pkg\n\n| config | steps |\n|---|---|\n| a | 1.5 |\n", status);
  EXPECT_EQ(status, 2) << out;
  EXPECT_NE(out.find("no Markdown table with a 'model' column"), std::string::npos) << out;
}

}  // namespace
}  // namespace cemrl
