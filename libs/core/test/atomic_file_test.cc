#include "emaphm/core/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace emaphm {
namespace {

namespace fs = std::filesystem;

fs::path TempDir() {
  fs::path d = fs::temp_directory_path() /
               ("emaphm_atomic_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(d);
  return d;
}

TEST(AtomicFileTest, WritesWholeFileAndLeavesNoTemporary) {
  const fs::path dir = TempDir();
  const fs::path target = dir / "out.txt";
  WriteFileAtomically(target.string(), "hello\n");
  std::ifstream in(target);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "hello\n");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

TEST(AtomicFileTest, UncommittedOutputIsRemovedAndTargetUntouched) {
  const fs::path dir = TempDir();
  const fs::path target = dir / "out.txt";
  {
    AtomicOutputFile out(target.string());
    std::ofstream(out.temp_path()) << "partial";
    // no Commit(): simulated failure
  }
  EXPECT_FALSE(fs::exists(target));
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(AtomicFileTest, UnwritableDirectoryThrows) {
  EXPECT_THROW(WriteFileAtomically("/nonexistent-dir/x/out.txt", "x"), std::runtime_error);
}

}  // namespace
}  // namespace emaphm
