// The model version guards the job's schema: every message and enum a job can carry, hashed
// from its descriptor (names, numbers, types, defaults), is pinned here to MODEL_VERSION_CURRENT.
// A field added to a job's messages fails this test until the version is raised (if the model
// changed: workers of the old build must then be refused) and the new fingerprint recorded.
#include <google/protobuf/descriptor.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <string>

#include "ribo/v1/ribo.pb.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;

// Every message and enum type reachable from `message`, by full name, as its descriptor prints.
void Collect(const Descriptor* message, std::map<std::string, std::string>* types) {
  if (!types->emplace(message->full_name(), message->DebugString()).second) return;
  for (int i = 0; i < message->field_count(); ++i) {
    const FieldDescriptor* field = message->field(i);
    if (field->message_type()) Collect(field->message_type(), types);
    if (field->enum_type()) {
      types->emplace(field->enum_type()->full_name(), field->enum_type()->DebugString());
    }
  }
}

std::uint64_t JobSchemaFingerprint() {
  std::map<std::string, std::string> types;
  Collect(pb::EvaluationJob::descriptor(), &types);
  std::uint64_t hash = 14695981039346656037ULL;  // FNV-1a, 64 bits.
  for (const auto& [name, text] : types) {
    for (const char c : name + "\n" + text) {
      hash ^= static_cast<unsigned char>(c);
      hash *= 1099511628211ULL;
    }
  }
  return hash;
}

TEST(ModelVersion, IsPinnedToTheJobsSchema) {
  // Model version -> the job schema's fingerprint under it.
  const std::map<int, std::uint64_t> pinned = {
      {2, 0xc46d892fd1163642ULL},
      {3, 0x6c0613638178495dULL},
  };
  const auto found = pinned.find(pb::MODEL_VERSION_CURRENT);
  ASSERT_NE(found, pinned.end()) << "MODEL_VERSION_CURRENT " << pb::MODEL_VERSION_CURRENT
                                 << " has no fingerprint here: record " << std::hex
                                 << JobSchemaFingerprint();
  EXPECT_EQ(JobSchemaFingerprint(), found->second)
      << "the job's schema changed: raise MODEL_VERSION_CURRENT in proto/ribo/v1/ribo.proto if "
         "the model changed, then record the fingerprint 0x"
      << std::hex << JobSchemaFingerprint() << " for it here";
}

}  // namespace
}  // namespace ribo
