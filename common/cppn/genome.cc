// Descriptions of genes for messages.
#include "common/cppn/genome.h"

namespace ribo {

std::string DescribeConnection(const ConnectionGene& gene) {
  return "connection gene " + std::to_string(gene.innovation) + " (" + std::to_string(gene.from) +
         " -> " + std::to_string(gene.to) + ")";
}

}  // namespace ribo
