#include "emaphm/core/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

TEST(AtomicFileTest, UnwritableTargetNamesTheTargetAndTheOsReason) {
  const fs::path dir = TempDir();
  const std::string target = (dir / "no-such-dir" / "out.txt").string();
  try {
    AtomicOutputFile out(target);
    FAIL() << "no error for " << target;
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write '" + target + "': No such file or directory");
  }
  try {
    WriteFileAtomically(dir.string(), "x");  // a directory as the target
    FAIL() << "no error for a directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write '" + dir.string() + "'"), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

// SIGTERM with the cleanup installed: the forked child dies by the signal (re-raised with the
// default action) and its live temporary file is gone; the committed one stays.
TEST(AtomicFileTest, SignalRemovesLiveTemporaryFilesAndStillKills) {
  const fs::path dir = TempDir();
  const std::string live = (dir / "live.h5").string(), done = (dir / "done.txt").string();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    InstallTemporaryFileCleanup();
    WriteFileAtomically(done, "ok");
    AtomicOutputFile out(live);
    std::ofstream(out.temp_path()) << "partial";
    ::raise(SIGTERM);
    ::_exit(0);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"done.txt"});
  fs::remove_all(dir);
}

}  // namespace
}  // namespace emaphm
