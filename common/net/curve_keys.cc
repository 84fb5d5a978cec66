// Key files and key pairs over libzmq's Z85 and CURVE functions.
#include "common/net/curve_keys.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zmq.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace ribo {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kZ85Alphabet =
    "0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ.-:+=^!/*?&<>()[]{}@%$#";

Result<std::string> ReadText(const std::string& path) {
  std::error_code error;
  if (fs::is_directory(path, error)) return Error{path + ": is a directory, not a key file"};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot read: " + std::strerror(errno)};
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string Trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return "";
  const auto last = s.find_last_not_of(" \t\r");
  return std::string(s.substr(first, last - first + 1));
}

Status WriteNew(const std::string& path, const std::string& text, mode_t mode, bool overwrite) {
  const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (overwrite ? O_TRUNC : O_EXCL);
  const int fd = open(path.c_str(), flags, mode);
  if (fd < 0) {
    if (errno == EEXIST) return Error{path + ": exists; give --force to replace it"};
    return Failure(path + ": cannot write: " + std::strerror(errno));
  }
  // The mode of a file that existed is not changed by open.
  const bool ok = fchmod(fd, mode) == 0 &&
                  write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) &&
                  fsync(fd) == 0;
  const int saved = errno;
  close(fd);
  if (!ok) return Failure(path + ": cannot write: " + std::strerror(saved));
  return Status::Ok();
}

}  // namespace

bool CurveAvailable() { return zmq_has("curve") != 0; }

Result<CurveKeyPair> GenerateCurveKeyPair() {
  std::array<char, kZ85KeyLength + 1> public_key{};
  std::array<char, kZ85KeyLength + 1> secret_key{};
  if (zmq_curve_keypair(public_key.data(), secret_key.data()) != 0) {
    return Failure(std::string("cannot make a CURVE key pair: ") + zmq_strerror(zmq_errno()));
  }
  return CurveKeyPair{public_key.data(), secret_key.data()};
}

std::string CurvePublicKey(const std::string& secret_key) {
  std::array<char, kZ85KeyLength + 1> public_key{};
  if (zmq_curve_public(public_key.data(), secret_key.c_str()) != 0) return "";
  return public_key.data();
}

std::string Z85KeyProblem(std::string_view key) {
  if (key.size() != kZ85KeyLength) {
    return "not a CURVE key: expected " + std::to_string(kZ85KeyLength) + " Z85 characters, got " +
           std::to_string(key.size());
  }
  for (std::size_t i = 0; i < key.size(); ++i) {
    if (kZ85Alphabet.find(key[i]) == std::string_view::npos) {
      return std::string("not a CURVE key: character '") + key[i] + "' at " +
             std::to_string(i + 1) + " is not Z85";
    }
  }
  std::array<std::uint8_t, kBinaryKeyLength> binary{};
  const std::string text(key);
  if (zmq_z85_decode(binary.data(), text.c_str()) == nullptr) {
    return "not a CURVE key: not valid Z85";
  }
  return "";
}

std::string Z85FromBinaryKey(std::string_view binary) {
  std::array<char, kZ85KeyLength + 1> text{};
  if (binary.size() != kBinaryKeyLength) return "";
  zmq_z85_encode(text.data(), reinterpret_cast<const std::uint8_t*>(binary.data()), binary.size());
  return text.data();
}

Result<std::vector<AuthorizedKey>> ParseKeyLines(std::string_view text, const std::string& path) {
  std::vector<AuthorizedKey> keys;
  std::size_t line_number = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string line = Trim(text.substr(start, end - start));
    start = end + 1;
    ++line_number;
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(line_number);
    const auto space = line.find_first_of(" \t");
    const std::string key = line.substr(0, space);
    // '#' is a Z85 digit, but no key starts with it (the group would exceed 32 bits).
    if (const std::string problem = Z85KeyProblem(key); !problem.empty()) {
      if (line[0] == '#') continue;
      return Error{where + ": " + problem};
    }
    std::string name = space == std::string::npos ? "" : Trim(line.substr(space));
    if (name.empty()) name = fs::path(path).filename().string();
    keys.push_back(AuthorizedKey{key, name, where});
  }
  return keys;
}

Result<AuthorizedKey> ParseSingleKey(std::string_view text, const std::string& path) {
  Result<std::vector<AuthorizedKey>> keys = ParseKeyLines(text, path);
  if (!keys) return keys.failure();
  if (keys->empty()) return Error{path + ": no key in the file"};
  if (keys->size() > 1) {
    return Error{(*keys)[1].origin + ": a second key; a key file holds one"};
  }
  return (*keys)[0];
}

Result<CurveKeyPair> ReadSecretKeyFile(const std::string& path) {
  Result<std::string> text = ReadText(path);
  if (!text) return text.failure();
  Result<AuthorizedKey> key = ParseSingleKey(*text, path);
  if (!key) return key.failure();
  const std::string public_key = CurvePublicKey(key->public_key);
  if (public_key.empty()) return Error{path + ": not a CURVE secret key"};
  return CurveKeyPair{public_key, key->public_key};
}

Result<std::string> ReadPublicKeyFile(const std::string& path) {
  Result<std::string> text = ReadText(path);
  if (!text) return text.failure();
  Result<AuthorizedKey> key = ParseSingleKey(*text, path);
  if (!key) return key.failure();
  return key->public_key;
}

void AllowList::Add(AuthorizedKey key) {
  const std::string public_key = key.public_key;
  keys_.emplace(public_key, std::move(key));
}

const AuthorizedKey* AllowList::Find(const std::string& public_key) const {
  const auto it = keys_.find(public_key);
  return it == keys_.end() ? nullptr : &it->second;
}

Result<AllowList> ReadAuthorizedKeys(const std::string& file_or_dir) {
  std::vector<std::string> files;
  std::error_code error;
  if (fs::is_directory(file_or_dir, error)) {
    for (const auto& entry : fs::directory_iterator(file_or_dir, error)) {
      const std::string name = entry.path().filename().string();
      if (name.starts_with(".") || entry.path().extension() != ".pub") continue;
      files.push_back(entry.path().string());
    }
    if (error) return Error{file_or_dir + ": cannot list: " + error.message()};
    std::sort(files.begin(), files.end());
    if (files.empty()) return Error{file_or_dir + ": no *.pub key files in the directory"};
  } else {
    files.push_back(file_or_dir);
  }
  AllowList allowed;
  for (const std::string& file : files) {
    Result<std::string> text = ReadText(file);
    if (!text) return text.failure();
    Result<std::vector<AuthorizedKey>> keys = ParseKeyLines(*text, file);
    if (!keys) return keys.failure();
    for (AuthorizedKey& key : *keys) allowed.Add(std::move(key));
  }
  if (allowed.size() == 0) return Error{file_or_dir + ": no keys listed"};
  return allowed;
}

Status WriteKeyPair(const std::string& prefix, const CurveKeyPair& pair, bool overwrite) {
  const std::string name = fs::path(prefix).filename().string();
  std::error_code error;
  for (const std::string& path : {prefix + ".key", prefix + ".pub"}) {
    if (!overwrite && fs::exists(path, error)) {
      return Error{path + ": exists; give --force to replace it"};
    }
  }
  const std::string secret_text = "# ribo CURVE secret key of " + name +
                                  ": keep it private. Its public key is in " + name + ".pub.\n" +
                                  pair.secret_key + "\n";
  if (Status written = WriteNew(prefix + ".key", secret_text, 0600, overwrite); !written) {
    return written;
  }
  return WriteNew(prefix + ".pub", pair.public_key + " " + name + "\n", 0644, overwrite);
}

}  // namespace ribo
