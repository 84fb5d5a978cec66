// A sweep directory's record of the model it was begun under: written by Create, read by Model,
// and a directory from before the record read as model 2.
#include "master/sweep/sweep_dir.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "ribo/v1/ribo.pb.h"

namespace ribo {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class SweepDirModel : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("ribo-sweep-dir-test-" +
             std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  Result<SweepDir> Made() { return SweepDir::Create(root_.string(), "name: \"t\"\n"); }
  fs::path root_;
};

TEST_F(SweepDirModel, ANewSweepIsOfThisBuildsModel) {
  Result<SweepDir> dir = Made();
  ASSERT_TRUE(dir.ok()) << dir.error();
  Result<std::string> text = ReadFile((root_ / "state/model").string());
  ASSERT_TRUE(text.ok()) << text.error();
  EXPECT_EQ(*text, std::to_string(::ribo::v1::MODEL_VERSION_CURRENT) + "\n");
  Result<std::uint32_t> model = dir->Model();
  ASSERT_TRUE(model.ok()) << model.error();
  EXPECT_EQ(*model, static_cast<std::uint32_t>(::ribo::v1::MODEL_VERSION_CURRENT));
}

TEST_F(SweepDirModel, ASweepFromBeforeTheRecordIsOfModel2) {
  ASSERT_TRUE(Made().ok());
  fs::remove(root_ / "state/model");
  Result<SweepDir> dir = SweepDir::Open(root_.string());
  ASSERT_TRUE(dir.ok()) << dir.error();
  Result<std::uint32_t> model = dir->Model();
  ASSERT_TRUE(model.ok()) << model.error();
  EXPECT_EQ(*model, 2u);
}

TEST_F(SweepDirModel, AModelThisBuildDoesNotComputeOrAGarbledRecordIsAnError) {
  ASSERT_TRUE(Made().ok());
  const std::string newer = std::to_string(::ribo::v1::MODEL_VERSION_CURRENT + 1);
  ASSERT_TRUE(WriteFileAtomically((root_ / "state/model").string(), newer + "\n").ok());
  Result<std::uint32_t> model = SweepDir::Open(root_.string())->Model();
  ASSERT_FALSE(model.ok());
  EXPECT_THAT(model.error(), HasSubstr("was begun under model " + newer));
  EXPECT_THAT(model.error(), HasSubstr("use a newer build"));
  for (const char* garbled : {"", "3", "three\n", "0\n", "3 \n"}) {
    ASSERT_TRUE(WriteFileAtomically((root_ / "state/model").string(), garbled).ok());
    model = SweepDir::Open(root_.string())->Model();
    ASSERT_FALSE(model.ok()) << "'" << garbled << "'";
    EXPECT_THAT(model.error(), HasSubstr("state/model: not a model version")) << garbled;
  }
}

}  // namespace
}  // namespace ribo
