// The genome's wire encoding, by hand: sizes first, then one pass of inline array writers.
#include "common/proto/genome_wire.h"

#include <google/protobuf/io/coded_stream.h>

#include <bit>
#include <cstdint>

#include "common/proto/convert.h"

namespace ribo {
namespace {

using google::protobuf::io::CodedOutputStream;

// Wire types of the protobuf encoding.
constexpr std::uint32_t kVarint = 0;
constexpr std::uint32_t kFixed64 = 1;
constexpr std::uint32_t kLengthDelimited = 2;

constexpr std::uint32_t Tag(int field, std::uint32_t wire_type) {
  return (static_cast<std::uint32_t>(field) << 3) | wire_type;
}

// Field numbers of ribo.v1.NodeGene, ConnectionGene and Genome (proto/ribo/v1/ribo.proto);
// tests/common/convert_test.cc (GenomeWireBytesAreTheSerializersBytes) checks these bytes
// against the generated serializer.
std::size_t NodeSize(const NodeGene& node) {
  return 3 + CodedOutputStream::VarintSize32(node.id) +
         CodedOutputStream::VarintSize32(static_cast<std::uint32_t>(KindToProto(node.kind))) +
         CodedOutputStream::VarintSize32(
             static_cast<std::uint32_t>(ActivationToProto(node.activation)));
}

std::size_t ConnectionSize(const ConnectionGene& c) {
  return 3 + CodedOutputStream::VarintSize64(c.innovation) +
         CodedOutputStream::VarintSize32(c.from) + CodedOutputStream::VarintSize32(c.to) + (1 + 8) +
         (1 + 1);
}

}  // namespace

void AppendGenomeField(int field_number, const Genome& genome, std::string* out) {
  std::size_t size = 1 + CodedOutputStream::VarintSize64(genome.id);
  for (const NodeGene& node : genome.nodes) {
    const std::size_t n = NodeSize(node);
    size += 1 + CodedOutputStream::VarintSize32(static_cast<std::uint32_t>(n)) + n;
  }
  for (const ConnectionGene& c : genome.connections) {
    const std::size_t n = ConnectionSize(c);
    size += 1 + CodedOutputStream::VarintSize32(static_cast<std::uint32_t>(n)) + n;
  }
  const std::uint32_t field_tag = Tag(field_number, kLengthDelimited);
  const std::size_t start = out->size();
  out->resize(start + CodedOutputStream::VarintSize32(field_tag) +
              CodedOutputStream::VarintSize32(static_cast<std::uint32_t>(size)) + size);
  // The array writers are inline: no stream, one resize.
  auto* p = reinterpret_cast<std::uint8_t*>(out->data() + start);
  const auto varint = [&p](std::uint32_t tag, std::uint64_t value) {
    p = CodedOutputStream::WriteTagToArray(tag, p);
    p = CodedOutputStream::WriteVarint64ToArray(value, p);
  };
  p = CodedOutputStream::WriteTagToArray(field_tag, p);
  p = CodedOutputStream::WriteVarint32ToArray(static_cast<std::uint32_t>(size), p);
  varint(Tag(1, kVarint), genome.id);
  for (const NodeGene& node : genome.nodes) {
    varint(Tag(2, kLengthDelimited), NodeSize(node));
    varint(Tag(1, kVarint), node.id);
    varint(Tag(2, kVarint), static_cast<std::uint32_t>(KindToProto(node.kind)));
    varint(Tag(3, kVarint), static_cast<std::uint32_t>(ActivationToProto(node.activation)));
  }
  for (const ConnectionGene& c : genome.connections) {
    varint(Tag(3, kLengthDelimited), ConnectionSize(c));
    varint(Tag(1, kVarint), c.innovation);
    varint(Tag(2, kVarint), c.from);
    varint(Tag(3, kVarint), c.to);
    p = CodedOutputStream::WriteTagToArray(Tag(4, kFixed64), p);
    p = CodedOutputStream::WriteLittleEndian64ToArray(std::bit_cast<std::uint64_t>(c.weight), p);
    varint(Tag(5, kVarint), c.enabled ? 1 : 0);
  }
}

}  // namespace ribo
