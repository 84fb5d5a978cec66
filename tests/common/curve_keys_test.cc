// CURVE key files: parsing, naming, errors that name the file and line, allow-lists from files
// and directories, and key pairs written with the right modes.
#include "common/net/curve_keys.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>

#include "tests/support/subprocess.h"

namespace ribo {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

// A fixed key pair (libzmq's test vectors).
constexpr char kPublic[] = "Yne@$w-vo<fVvi]a<NY6T1ed:M$fCG*[IaLV{hID";
constexpr char kSecret[] = "D:)Q[IlAW!ahhC2ac:9*A}h:p?([4%wOTJ%JR%cs";

TEST(CurveKeys, CurveIsAvailableAndPairsAreFresh) {
  ASSERT_TRUE(CurveAvailable());
  Result<CurveKeyPair> a = GenerateCurveKeyPair();
  Result<CurveKeyPair> b = GenerateCurveKeyPair();
  ASSERT_TRUE(a && b);
  EXPECT_NE(a->secret_key, b->secret_key);
  EXPECT_EQ(Z85KeyProblem(a->public_key), "");
  EXPECT_EQ(CurvePublicKey(a->secret_key), a->public_key);
}

TEST(CurveKeys, PublicKeyIsDerivedFromTheSecret) { EXPECT_EQ(CurvePublicKey(kSecret), kPublic); }

TEST(CurveKeys, KeyProblemsSayWhatIsWrong) {
  EXPECT_EQ(Z85KeyProblem(kPublic), "");
  EXPECT_THAT(Z85KeyProblem("abc"), HasSubstr("expected 40 Z85 characters, got 3"));
  std::string bad = kPublic;
  bad[7] = '"';
  EXPECT_THAT(Z85KeyProblem(bad), HasSubstr("character '\"' at 8 is not Z85"));
}

TEST(CurveKeys, BinaryKeysEncodeToZ85) {
  std::string binary(kBinaryKeyLength, '\0');
  EXPECT_EQ(Z85FromBinaryKey(binary), std::string(40, '0'));
  EXPECT_EQ(Z85FromBinaryKey("short"), "");
}

TEST(CurveKeys, KeyLinesSkipCommentsAndTakeNames) {
  const std::string text = std::string("# workers of node 3\n\n") + kPublic + "  node-3 worker\n";
  Result<std::vector<AuthorizedKey>> keys = ParseKeyLines(text, "keys.txt");
  ASSERT_TRUE(keys) << keys.error();
  ASSERT_EQ(keys->size(), 1u);
  EXPECT_EQ((*keys)[0].public_key, kPublic);
  EXPECT_EQ((*keys)[0].name, "node-3 worker");
  EXPECT_EQ((*keys)[0].origin, "keys.txt:3");
}

TEST(CurveKeys, NoKeyStartsWithHashSoHashLinesAreComments) {
  // '#' is the last Z85 digit: a 5-character group starting with it exceeds 32 bits.
  EXPECT_NE(Z85KeyProblem("#" + std::string(kPublic).substr(1)), "");
  Result<AuthorizedKey> parsed =
      ParseSingleKey(std::string("#") + kPublic + "\n" + kPublic, "dir/w.pub");
  ASSERT_TRUE(parsed) << parsed.error();
  EXPECT_EQ(parsed->public_key, kPublic);
  EXPECT_EQ(parsed->origin, "dir/w.pub:2");
  EXPECT_EQ(parsed->name, "w.pub");  // Unnamed: the file's name.
}

TEST(CurveKeys, ErrorsNameTheFileAndLine) {
  Result<std::vector<AuthorizedKey>> bad =
      ParseKeyLines(std::string(kPublic) + "\nnot-a-key at all\n", "allowed");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error(), "allowed:2: not a CURVE key: expected 40 Z85 characters, got 9");
  Result<AuthorizedKey> none = ParseSingleKey("# nothing\n", "m.pub");
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error(), "m.pub: no key in the file");
  Result<AuthorizedKey> two = ParseSingleKey(std::string(kPublic) + "\n" + kSecret + "\n", "m.pub");
  ASSERT_FALSE(two);
  EXPECT_EQ(two.error(), "m.pub:2: a second key; a key file holds one");
}

TEST(CurveKeys, ReadingMissingFilesNamesThem) {
  Result<CurveKeyPair> secret = ReadSecretKeyFile("/nonexistent/m.key");
  ASSERT_FALSE(secret);
  EXPECT_THAT(secret.error(), HasSubstr("/nonexistent/m.key: cannot read"));
  Result<AllowList> allowed = ReadAuthorizedKeys("/nonexistent/keys");
  ASSERT_FALSE(allowed);
  EXPECT_THAT(allowed.error(), HasSubstr("/nonexistent/keys: cannot read"));
}

TEST(CurveKeys, WrittenPairsReadBackWithModes) {
  TempDir dir;
  const std::string prefix = dir.path() + "/worker-1";
  ASSERT_TRUE(WriteKeyPair(prefix, CurveKeyPair{kPublic, kSecret}, false));
  struct stat info {};
  ASSERT_EQ(stat((prefix + ".key").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600u);
  Result<CurveKeyPair> pair = ReadSecretKeyFile(prefix + ".key");
  ASSERT_TRUE(pair) << pair.error();
  EXPECT_EQ(pair->secret_key, kSecret);
  EXPECT_EQ(pair->public_key, kPublic);
  Result<std::string> public_key = ReadPublicKeyFile(prefix + ".pub");
  ASSERT_TRUE(public_key) << public_key.error();
  EXPECT_EQ(*public_key, kPublic);
  // No silent overwrite.
  Status again = WriteKeyPair(prefix, CurveKeyPair{kPublic, kSecret}, false);
  ASSERT_FALSE(again);
  EXPECT_THAT(again.error(), HasSubstr("worker-1.key: exists; give --force"));
  EXPECT_TRUE(WriteKeyPair(prefix, CurveKeyPair{kPublic, kSecret}, true));
}

TEST(CurveKeys, AllowListFromADirectoryOfPubFiles) {
  TempDir dir;
  Result<CurveKeyPair> other = GenerateCurveKeyPair();
  ASSERT_TRUE(other);
  ASSERT_TRUE(WriteKeyPair(dir.path() + "/a", CurveKeyPair{kPublic, kSecret}, false));
  ASSERT_TRUE(WriteKeyPair(dir.path() + "/b", *other, false));
  dir.Write(".hidden.pub", "garbage\n");  // Skipped, like a Secret's ..data entries.
  dir.Write("notes.txt", "garbage\n");    // Not a .pub file.
  Result<AllowList> allowed = ReadAuthorizedKeys(dir.path());
  ASSERT_TRUE(allowed) << allowed.error();
  EXPECT_EQ(allowed->size(), 2u);
  ASSERT_NE(allowed->Find(kPublic), nullptr);
  EXPECT_EQ(allowed->Find(kPublic)->name, "a");
  EXPECT_NE(allowed->Find(other->public_key), nullptr);
  EXPECT_EQ(allowed->Find(CurvePublicKey(other->public_key)), nullptr);
}

TEST(CurveKeys, AnEmptyAllowListIsAnError) {
  TempDir dir;
  Result<AllowList> empty_dir = ReadAuthorizedKeys(dir.path());
  ASSERT_FALSE(empty_dir);
  EXPECT_THAT(empty_dir.error(), HasSubstr("no *.pub key files"));
  Result<AllowList> empty_file = ReadAuthorizedKeys(dir.Write("keys", "# none yet\n"));
  ASSERT_FALSE(empty_file);
  EXPECT_THAT(empty_file.error(), HasSubstr("keys: no keys listed"));
}

TEST(CurveKeys, FirstNameOfADuplicateKeyWins) {
  AllowList allowed;
  allowed.Add(AuthorizedKey{kPublic, "first", "f:1"});
  allowed.Add(AuthorizedKey{kPublic, "second", "f:2"});
  EXPECT_EQ(allowed.size(), 1u);
  EXPECT_EQ(allowed.Find(kPublic)->name, "first");
}

}  // namespace
}  // namespace ribo
