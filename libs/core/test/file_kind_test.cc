// DetectFileKind: the file system first, then the HDF5 signature, then the extension.
#include "emaphm/core/file_kind.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace emaphm {
namespace {

namespace fs = std::filesystem;

TEST(FileKind, DirectorySignatureAndExtension) {
  const fs::path dir =
      fs::temp_directory_path() / ("emaphm_file_kind_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    return (dir / name).string();
  };
  const std::string sig("\x89HDF\r\n\x1a\n", 8);
  EXPECT_EQ(DetectFileKind(dir.string()), FileKind::kDirectory);
  EXPECT_EQ(DetectFileKind((dir / "absent.yaml").string()), FileKind::kMissing);
  EXPECT_EQ(DetectFileKind(write("run.yaml", sig + "rest")), FileKind::kHdf5);  // content wins
  EXPECT_EQ(DetectFileKind(write("ub.dat", std::string(512, ' ') + sig)), FileKind::kHdf5);
  EXPECT_EQ(DetectFileKind(write("s.YML", "a: 1\n")), FileKind::kYaml);
  EXPECT_EQ(DetectFileKind(write("r.json", "{}")), FileKind::kJson);
  EXPECT_EQ(DetectFileKind(write("d.csv", "time [s]\n0\n")), FileKind::kCsv);
  EXPECT_EQ(DetectFileKind(write("fake.h5", "not hdf5")), FileKind::kOther);
  EXPECT_EQ(DescribeFileKind(FileKind::kHdf5), "an HDF5 file");
  EXPECT_EQ(DescribeFileKind(FileKind::kYaml), "a YAML file");
  EXPECT_EQ(DescribeFileKind(FileKind::kDirectory), "a directory");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace emaphm
