// Child processes: their output, input, directory and exit status, and a program not found.
#include "common/ops/child_process.h"

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace ribo {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class ChildProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ribo-child-" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Read(const std::string& name) const {
    std::ifstream file(dir_ / name);
    std::stringstream text;
    text << file.rdbuf();
    return text.str();
  }
  fs::path dir_;
};

TEST_F(ChildProcessTest, OutputAndErrorGoToTheFileAndTheExitStatusComesBack) {
  ChildSpec spec;
  spec.argv = {"sh", "-c", "echo out; echo err >&2; pwd; exit 3"};
  spec.directory = dir_.string();
  spec.output = (dir_ / "log").string();
  Result<pid_t> pid = StartChild(spec);
  ASSERT_TRUE(pid.ok()) << pid.error();
  EXPECT_EQ(WaitChild(*pid), 3);
  EXPECT_EQ(Read("log"), "out\nerr\n" + fs::canonical(dir_).string() + "\n");
  // Appended to, or truncated.
  spec.argv = {"sh", "-c", "echo again"};
  spec.append = true;
  EXPECT_EQ(WaitChild(StartChild(spec).value()), 0);
  EXPECT_THAT(Read("log"), ::testing::EndsWith("\nagain\n"));
  spec.append = false;
  EXPECT_EQ(WaitChild(StartChild(spec).value()), 0);
  EXPECT_EQ(Read("log"), "again\n");
}

TEST_F(ChildProcessTest, ItReadsTheInputGivenElseNothing) {
  int fds[2];
  ASSERT_EQ(pipe2(fds, O_CLOEXEC), 0);
  ChildSpec spec;
  spec.argv = {"cat"};
  spec.input = fds[0];
  spec.output = (dir_ / "cat").string();
  Result<pid_t> pid = StartChild(spec);
  close(fds[0]);
  ASSERT_TRUE(pid.ok());
  ASSERT_EQ(write(fds[1], "frames", 6), 6);
  close(fds[1]);  // cat ends only if it holds no write end itself.
  EXPECT_EQ(WaitChild(*pid), 0);
  EXPECT_EQ(Read("cat"), "frames");
  spec.input = -1;  // /dev/null: cat ends at once.
  EXPECT_EQ(WaitChild(StartChild(spec).value()), 0);
  EXPECT_EQ(Read("cat"), "");
}

TEST_F(ChildProcessTest, AProgramNotFoundExitsCannotRunAndSaysSo) {
  ChildSpec spec;
  spec.argv = {"ribo-no-such-program"};
  spec.output = (dir_ / "log").string();
  EXPECT_EQ(WaitChild(StartChild(spec).value()), kCannotRun);
  EXPECT_EQ(Read("log"), "cannot run ribo-no-such-program\n");
  spec.argv = {"true"};
  spec.directory = (dir_ / "missing").string();
  EXPECT_EQ(WaitChild(StartChild(spec).value()), 126);
  EXPECT_FALSE(StartChild(ChildSpec{}).ok()) << "no program";
}

}  // namespace
}  // namespace ribo
