// Network: a genome compiled into a feed-forward network that is cheap to activate many times.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "common/cppn/activation.h"
#include "common/cppn/genome.h"
#include "common/util/result.h"

namespace ribo {

class Network {
 public:
  // Checks the genome and orders its nodes topologically (ties by node id). Fails, naming the
  // gene, on: a repeated node id or innovation number, a connection to a node that does not
  // exist or into an input or bias node, a non-finite weight, or enabled connections that form
  // a cycle. Disabled connections take no part in the network but must still be well-formed.
  static Result<Network> Compile(const Genome& genome);

  std::size_t num_inputs() const { return num_inputs_; }
  std::size_t num_outputs() const { return output_slots_.size(); }

  // The output node genes, in node id order.
  std::span<const NodeGene> output_nodes() const { return output_nodes_; }

  // Sets the inputs (in node id order), the bias nodes to `bias` (NEAT's 1 unless a user feeds
  // them otherwise), and computes every node once in topological order. The output nodes'
  // sigmoids have slope `output_slope`, the hidden nodes' kNeatSigmoidSlope. REQUIRES:
  // inputs.size() == num_inputs(), outputs.size() == num_outputs(). Not thread-safe: uses the
  // network's own scratch values.
  void Activate(std::span<const double> inputs, std::span<double> outputs,
                double output_slope = kNeatSigmoidSlope, double bias = 1.0);

 private:
  struct Link {
    std::uint32_t source;  // Slot of the source node's value.
    double weight;
  };
  struct Unit {  // A hidden or output node, in topological order.
    std::uint32_t slot;
    Activation activation;
    bool output;               // An output node: its sigmoid takes the output slope.
    std::uint32_t first_link;  // Its incoming links are links_[first_link, end_link).
    std::uint32_t end_link;
  };

  Network() = default;

  std::size_t num_inputs_ = 0;
  std::size_t num_bias_ = 0;
  std::vector<Unit> units_;
  std::vector<Link> links_;
  std::vector<std::uint32_t> output_slots_;  // In output node id order.
  std::vector<NodeGene> output_nodes_;       // The same order.
  std::vector<double> values_;               // One slot per node: inputs, biases, then units.
};

}  // namespace ribo
