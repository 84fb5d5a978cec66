// CURVE keys for the master-worker protocol: key files in Z85 text, key pairs, and the list of
// worker keys a master accepts. A key file holds a 40-character Z85 key at the start of a line,
// followed by words that name it; blank lines and lines starting with '#' are ignored.
//
//   PREFIX.key   the secret key (mode 0600); its public key is derived from it
//   PREFIX.pub   the public key, "KEY NAME"
//   authorized   one public key a line, "KEY NAME"; or a directory of *.pub files
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "common/util/result.h"

namespace ribo {

inline constexpr std::size_t kZ85KeyLength = 40;     // Characters of a key in Z85.
inline constexpr std::size_t kBinaryKeyLength = 32;  // Bytes of a key.

struct CurveKeyPair {
  std::string public_key;  // Z85, 40 characters.
  std::string secret_key;  // Z85, 40 characters.
};

// A public key a master accepts, with the name it logs and where it was read.
struct AuthorizedKey {
  std::string public_key;  // Z85.
  std::string name;        // The words after the key, or the file's name.
  std::string origin;      // "FILE:LINE".
};

// Whether this libzmq was built with CURVE.
bool CurveAvailable();

// A fresh key pair from libzmq's generator. Fails when libzmq has no CURVE.
Result<CurveKeyPair> GenerateCurveKeyPair();

// The public key of a secret key (both Z85). REQUIRES: IsZ85Key(secret_key).
std::string CurvePublicKey(const std::string& secret_key);

// An empty string when `key` is a valid Z85 CURVE key, else what is wrong with it.
std::string Z85KeyProblem(std::string_view key);

// The Z85 text of a 32-byte binary key (as a ZAP request carries it). REQUIRES: 32 bytes.
std::string Z85FromBinaryKey(std::string_view binary);

// The key lines of a key file's text, parsed; errors name `path` and the line.
Result<std::vector<AuthorizedKey>> ParseKeyLines(std::string_view text, const std::string& path);

// The one key of a key file's text; an error when it holds none or several.
Result<AuthorizedKey> ParseSingleKey(std::string_view text, const std::string& path);

// A secret key file, with its public key derived. Errors name the file.
Result<CurveKeyPair> ReadSecretKeyFile(const std::string& path);
// A public key file (PREFIX.pub). Errors name the file.
Result<std::string> ReadPublicKeyFile(const std::string& path);

// The public keys a master accepts; looked up by Z85 text.
class AllowList {
 public:
  // Adds a key; a key already listed keeps its first name.
  void Add(AuthorizedKey key);
  // The entry of `public_key` (Z85), or nullptr when it is not listed.
  const AuthorizedKey* Find(const std::string& public_key) const;
  std::size_t size() const { return keys_.size(); }

 private:
  std::map<std::string, AuthorizedKey> keys_;  // By Z85 public key.
};

// An authorized-keys file, or every *.pub file of a directory (in name order; hidden files,
// such as a Kubernetes Secret's ..data links, are skipped). An error when none is listed.
Result<AllowList> ReadAuthorizedKeys(const std::string& file_or_dir);

// Writes PREFIX.key (mode 0600) and PREFIX.pub, named by the prefix's file name. Refuses to
// overwrite existing files unless `overwrite`.
Status WriteKeyPair(const std::string& prefix, const CurveKeyPair& pair, bool overwrite);

}  // namespace ribo
