// AppendGenomeField: a genome written straight into protobuf's wire format, as leveldb's
// coding.h writes its own: the master serialises every job's genome this way, without building
// the message.
#pragma once

#include <string>

#include "common/cppn/genome.h"

namespace ribo {

// Appends the genome as field `field_number` of an enclosing message, in the wire format: the
// bytes serialising GenomeToProto(genome) there would give.
void AppendGenomeField(int field_number, const Genome& genome, std::string* out);

}  // namespace ribo
