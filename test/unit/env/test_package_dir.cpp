// packageDir(): $CEMRL_PACKAGE_DIR wins (and a wrong one is named, not silently passed
// over); without it a build-tree binary falls through the devel space's share/cemrl_ros
// (catkin's cmake files only, no models/) to the source tree. The install-space lookup
// itself needs an installed, relocated binary: scripts/check_install.sh.
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "cemrl/env/env_config.h"

namespace {

// Sets or unsets CEMRL_PACKAGE_DIR for one test and puts back what was there.
class PackageDirEnv {
 public:
  explicit PackageDirEnv(const std::optional<std::string>& value) {
    if (const char* old = std::getenv("CEMRL_PACKAGE_DIR")) old_ = old;
    if (value) {
      setenv("CEMRL_PACKAGE_DIR", value->c_str(), 1);
    } else {
      unsetenv("CEMRL_PACKAGE_DIR");
    }
  }
  ~PackageDirEnv() {
    if (old_) {
      setenv("CEMRL_PACKAGE_DIR", old_->c_str(), 1);
    } else {
      unsetenv("CEMRL_PACKAGE_DIR");
    }
  }
  PackageDirEnv(const PackageDirEnv&) = delete;
  PackageDirEnv& operator=(const PackageDirEnv&) = delete;

 private:
  std::optional<std::string> old_;
};

}  // namespace

TEST(PackageDir, BuildTreeBinariesUseTheSourceTree) {
  PackageDirEnv env(std::nullopt);
  const std::string dir = cemrl::packageDir();
  EXPECT_EQ(dir, CEMRL_PACKAGE_DIR);
  EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/models/half_cheetah.xml")) << dir;
}

TEST(PackageDir, TheEnvironmentVariableWins) {
  const std::string tmp = std::filesystem::temp_directory_path().string();
  PackageDirEnv env(tmp);
  EXPECT_EQ(cemrl::packageDir(), tmp);
}

TEST(PackageDir, AMissingEnvironmentDirectoryIsNamed) {
  const std::string missing = "/nonexistent/cemrl_package_dir_test";
  PackageDirEnv env(missing);
  try {
    cemrl::packageDir();
    FAIL() << "no error for CEMRL_PACKAGE_DIR=" << missing;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("CEMRL_PACKAGE_DIR"), std::string::npos) << what;
    EXPECT_NE(what.find(missing), std::string::npos) << what;
  }
}
