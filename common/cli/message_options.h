// Command-line options generated from a schema message: one `--field-name VALUE` per scalar
// field, with the field's default in the help, so every model number is settable from the CLI
// without a list to keep in sync.
#pragma once

#include <google/protobuf/message.h>

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "common/util/result.h"

namespace ribo {

class MessageOptions {
 public:
  // Adds an option to `app` for every singular scalar or enum field of `prototype`'s type, in
  // the group `group`. `prototype` only supplies the type; it is not kept.
  MessageOptions(CLI::App& app, const google::protobuf::Message& prototype,
                 const std::string& group);

  // Writes the options given on the command line into `message` (of the prototype's type).
  // Fails naming the option when a value does not parse as the field's type.
  Status Apply(google::protobuf::Message* message) const;

 private:
  struct Field {
    std::string field_name;  // time_step_s
    std::string flag;        // --time-step-s
    std::string value;       // As given; empty when absent.
    CLI::Option* option = nullptr;
  };
  std::vector<Field> fields_;  // Stable addresses: sized once in the constructor.
};

}  // namespace ribo
