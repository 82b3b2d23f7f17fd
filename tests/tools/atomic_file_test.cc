#include "pathwarp/tools/atomic_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

namespace fs = std::filesystem;
using ::pathwarp::testing::ReadAll;
using ::pathwarp::testing::TempDir;

// files in `dir` (names only)
std::vector<std::string> Listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST(AtomicFileTest, CreatesParentsAndLeavesNoTemporaryFile) {
  TempDir dir;
  const fs::path path = dir.path() / "a" / "b" / "file.txt";
  WriteFileAtomically(path.string(), "first");
  EXPECT_EQ(ReadAll(path.string()), "first");
  WriteFileAtomically(path.string(), "second, longer");
  EXPECT_EQ(ReadAll(path.string()), "second, longer");
  WriteFileAtomically(path.string(), "");
  EXPECT_EQ(ReadAll(path.string()), "");
  EXPECT_EQ(Listing(path.parent_path()), std::vector<std::string>{"file.txt"});
}

TEST(AtomicFileTest, PathIsADirectory) {
  TempDir dir;
  const fs::path path = dir.path() / "plan.json";
  fs::create_directories(path / "inside");
  try {
    WriteFileAtomically(path.string(), "x");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_directory(path / "inside"));
  EXPECT_EQ(Listing(dir.path()), std::vector<std::string>{"plan.json"});
}

TEST(AtomicFileTest, ParentIsAFile) {
  TempDir dir;
  dir.Write("file", "keep");
  const fs::path path = dir.path() / "file" / "plan.json";
  try {
    WriteFileAtomically(path.string(), "x");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadAll((dir.path() / "file").string()), "keep");
  EXPECT_EQ(Listing(dir.path()), std::vector<std::string>{"file"});
}

TEST(AtomicFileTest, DirectoryNotWritable) {
  if (::geteuid() == 0) GTEST_SKIP() << "root can write anywhere";
  TempDir dir;
  const std::string path = dir.Write("locked/plan.json", "old");
  fs::permissions(dir.path() / "locked", fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(WriteFileAtomically(path, "new"), std::runtime_error);
  fs::permissions(dir.path() / "locked", fs::perms::owner_all);
  EXPECT_EQ(ReadAll(path), "old");
  EXPECT_EQ(Listing(dir.path() / "locked"), std::vector<std::string>{"plan.json"});
}

// a write that fails half-way (file size limit) keeps the old file whole
TEST(AtomicFileTest, FailedWriteDoesNotClobber) {
  TempDir dir;
  const std::string path = dir.Write("plan.json", "old contents");

  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  rlimit small = saved;
  small.rlim_cur = 1000;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  void (*saved_handler)(int) = ::signal(SIGXFSZ, SIG_IGN);

  bool threw = false;
  std::string message;
  try {
    WriteFileAtomically(path, std::string(100000, 'x'));
  } catch (const std::runtime_error& e) {
    threw = true;
    message = e.what();
  }
  ::signal(SIGXFSZ, saved_handler);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &saved), 0);

  EXPECT_TRUE(threw);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_EQ(ReadAll(path), "old contents");
  EXPECT_EQ(Listing(dir.path()), std::vector<std::string>{"plan.json"});
}

}  // namespace
}  // namespace pathwarp
