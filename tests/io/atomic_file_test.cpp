#include "uavplan/core/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace uavplan {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

class AtomicFile : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("uavplan_atomic_" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(AtomicFile, WritesAndReplacesWholeFiles) {
  write_file_atomically(dir_ / "a.txt", "first version, rather long\n");
  EXPECT_EQ(read_text(dir_ / "a.txt"), "first version, rather long\n");
  write_file_atomically(dir_ / "a.txt", "second\n");
  EXPECT_EQ(read_text(dir_ / "a.txt"), "second\n");
  EXPECT_EQ(entries(dir_), 1u);  // no temporary left beside it
}

TEST_F(AtomicFile, MissingDirectoryFailsAndLeavesNothing) {
  const fs::path target = dir_ / "missing" / "a.txt";
  try {
    write_file_atomically(target, "content");
    FAIL() << "write into a missing directory succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "missing"));
  EXPECT_EQ(entries(dir_), 0u);
}

TEST_F(AtomicFile, FailingWriterKeepsTheOldFileAndLeavesNoTemporary) {
  const fs::path target = dir_ / "metrics.json";
  write_file_atomically(target, "{\"old\": true}\n");
  EXPECT_THROW(write_file_atomically(target,
                                     [](std::ostream& out) {
                                       out << "{\"partial\": ";
                                       throw std::runtime_error("generator failed half way");
                                     }),
               std::runtime_error);
  EXPECT_EQ(read_text(target), "{\"old\": true}\n");
  EXPECT_EQ(entries(dir_), 1u);
}

TEST_F(AtomicFile, FailingWriterCreatesNoFile) {
  const fs::path target = dir_ / "new.csv";
  EXPECT_THROW(write_file_atomically(target,
                                     [](std::ostream& out) {
                                       out << "x,y,z\n1,2,";
                                       out.setstate(std::ios::badbit);  // as a full disk would
                                     }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(target));
  EXPECT_EQ(entries(dir_), 0u);
}

TEST_F(AtomicFile, TargetThatIsADirectoryFailsCleanly) {
  fs::create_directories(dir_ / "taken");
  fs::create_directories(dir_ / "taken" / "child");  // a non-empty directory cannot be replaced
  EXPECT_THROW(write_file_atomically(dir_ / "taken", "x"), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(dir_ / "taken"));
  EXPECT_EQ(entries(dir_), 1u);
}

}  // namespace
}  // namespace uavplan
