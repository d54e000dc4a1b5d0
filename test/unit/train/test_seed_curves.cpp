// scripts/seed_curves.py on progress.csv files written here: each seed's first env step
// at a released figure, the median curve's (which can differ from the median of the
// seeds' firsts), "never" where a curve does not get there, and the median curve's last
// value with the seeds' range.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cemrl/env/env_config.h"
#include "run_command.h"

namespace cemrl {
namespace {

namespace fs = std::filesystem;

TEST(SeedCurves, FirstCrossingsPerSeedAndOfTheMedianCurve) {
  const fs::path dir = testing::TempDir() + "cemrl_seed_curves";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // Returns at 100, 200, 300 and 400 env steps; the released cheetah-stationary-vel
  // figures are -39.0, -22.7 and -19.0.
  const std::vector<std::vector<std::string>> seeds = {
      {"-50", "-30", "-20", "-25"}, {"-45", "-40", "-22", "-18"}, {"-60", "-50", "-38", "-21"}};
  std::string files;
  for (size_t i = 0; i < seeds.size(); ++i) {
    const fs::path p = dir / ("progress_seed" + std::to_string(i) + ".csv");
    std::ofstream out(p);
    out << "epoch,env_steps,eval_return_fixed\n";
    for (int e = 0; e < 4; ++e) out << e + 1 << ',' << 100 * (e + 1) << ',' << seeds[i][e] << '\n';
    files += " " + p.string();
  }
  int status = 0;
  const std::string out = runCommand("/usr/bin/python3 " + packageDir() +
                                         "/scripts/seed_curves.py --reference "
                                         "cheetah-stationary-vel" + files + " 2>&1",
                                     status);
  ASSERT_EQ(status, 0) << out;
  // -39.0: seeds at 200, 300, 300; the median curve (-50, -40, -22, -21) at 300.
  EXPECT_NE(out.find("reaches -39.0 (released at 200k): median curve 0.3k; per seed 0.2k, 0.3k, 0.3k"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("reaches -22.7 (released at 1000k): median curve 0.3k; per seed 0.3k, 0.3k, 0.4k"),
            std::string::npos)
      << out;
  // -19.0: one seed gets there, the median curve does not.
  EXPECT_NE(out.find("reaches -19.0 (released at 2000k): median curve never; per seed never, 0.4k, never"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("median curve at 0.4k: -21.0 (seeds -25.0 to -18.0)"), std::string::npos) << out;
  EXPECT_NE(out.find("eval_return_switch (task changes inside episodes): no epoch evaluated"),
            std::string::npos)
      << out;

  const std::string bad = runCommand("/usr/bin/python3 " + packageDir() +
                                         "/scripts/seed_curves.py --reference nope" + files + " 2>&1",
                                     status);
  EXPECT_NE(status, 0) << bad;
  EXPECT_NE(bad.find("unknown reference 'nope'"), std::string::npos) << bad;
}

}  // namespace
}  // namespace cemrl
