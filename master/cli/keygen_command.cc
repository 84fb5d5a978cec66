// Key pair generation for the command line.
#include "master/cli/keygen_command.h"

#include <cstdio>

#include "common/cli/exit_status.h"
#include "common/net/curve_keys.h"

namespace ribo {

KeygenCommand::KeygenCommand(CLI::App& app) {
  command_ = app.add_subcommand(
      "keygen",
      "Write a CURVE key pair: PREFIX.key (secret, mode 0600) and PREFIX.pub (public, for "
      "--authorized-keys or --master-key)");
  command_->add_option("--out", prefix_, "Path prefix of the two files, e.g. keys/worker")
      ->required()
      ->type_name("PREFIX");
  command_->add_flag("--force", force_, "Replace existing files");
}

int KeygenCommand::Run() const {
  Result<CurveKeyPair> pair = GenerateCurveKeyPair();
  if (!pair) return ReportError("ribo-master keygen", Failure(pair.error()));
  if (Status written = WriteKeyPair(prefix_, *pair, force_); !written) {
    return ReportError("ribo-master keygen", written.failure());
  }
  std::printf("%s.key: secret key (keep it private)\n%s.pub: public key %s\n", prefix_.c_str(),
              prefix_.c_str(), pair->public_key.c_str());
  return kExitDone;
}

}  // namespace ribo
