// The master's own cost per generation (speciation and reproduction, without evaluation) at
// several population sizes, on the fold-target problem so that genomes grow as in real runs.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "common/cli/guarded_main.h"
#include "master/domains/fold_target.h"
#include "master/neat/neat.h"

namespace {

struct Figures {
  double mean_us = 0.0;  // Per Advance(), over all generations.
  double max_us = 0.0;
  double mean_connections = 0.0;  // Per genome, in the last generation.
  std::size_t species = 0;        // In the last generation.
  // Species in the second half of the run, where the genomes have grown.
  double late_species_mean = 0.0;
  std::uint32_t late_species_min = 0;
  std::uint32_t late_species_max = 0;
  double elite_share = 0.0;      // Of all offspring bred, over the run.
  double crossover_share = 0.0;  // Of the non-elite offspring.
};

Figures Measure(std::uint32_t population, std::uint32_t generations, std::uint64_t seed) {
  ribo::NeatConfig config;
  config.population_size = population;
  const ribo::FoldTarget target = ribo::DefaultFoldTarget();
  const ribo::Problem problem = ribo::FoldTargetProblem(target);
  ribo::Neat run = ribo::Neat::Start(config, problem.seed, seed).value();
  Figures figures;
  double total_us = 0.0;
  for (std::uint32_t g = 0; g < generations; ++g) {
    for (const ribo::Job& job : run.PendingJobs()) {
      (void)run.Report(job.key, problem.score(*job.genome).value().fitness).value();
    }
    const auto start = std::chrono::steady_clock::now();
    (void)run.Advance().value();
    const std::chrono::duration<double, std::micro> took = std::chrono::steady_clock::now() - start;
    total_us += took.count();
    figures.max_us = std::max(figures.max_us, took.count());
  }
  figures.mean_us = total_us / generations;
  double connections = 0.0;
  for (const ribo::Individual& individual : run.state().population) {
    connections += static_cast<double>(individual.genome.connections.size());
  }
  figures.mean_connections = connections / population;
  figures.species = run.state().species.size();
  const auto& history = run.state().history;
  const std::size_t half = history.size() / 2;
  figures.late_species_min = history[half].species;
  for (std::size_t g = half; g < history.size(); ++g) {
    figures.late_species_mean += history[g].species;
    figures.late_species_min = std::min(figures.late_species_min, history[g].species);
    figures.late_species_max = std::max(figures.late_species_max, history[g].species);
  }
  figures.late_species_mean /= static_cast<double>(history.size() - half);
  double elites = 0;
  double crossover = 0;
  double mutation = 0;
  for (const ribo::GenerationStats& stats : history) {
    elites += stats.elites;
    crossover += stats.crossover_offspring;
    mutation += stats.mutation_offspring;
  }
  figures.elite_share = elites / (elites + crossover + mutation);
  figures.crossover_share = crossover / (crossover + mutation);
  return figures;
}

int Main(int argc, char** argv) {
  CLI::App app{"ribo-bench-neat: the NEAT master's cost per generation, evaluation excluded"};
  std::vector<std::uint32_t> populations = {100, 1000};
  std::uint32_t generations = 200;
  std::uint64_t seed = 1;
  app.add_option("--populations", populations, "Population sizes")->capture_default_str();
  app.add_option("--generations", generations, "Generations per size")->capture_default_str();
  app.add_option("--seed", seed, "Seed of the runs")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  if (generations == 0) {
    std::fprintf(stderr, "ribo-bench-neat: --generations must be at least 1\n");
    return 2;
  }
  std::printf("%-10s %-11s %14s %14s %16s %8s %24s %8s %10s\n", "population", "generations",
              "mean us/gen", "max us/gen", "genes/genome", "species", "2nd half: species (range)",
              "elites", "crossover");
  for (std::uint32_t population : populations) {
    const Figures f = Measure(population, generations, seed);
    std::printf("%-10u %-11u %14.1f %14.1f %16.1f %8zu %15.1f (%u-%u) %7.1f%% %9.1f%%\n",
                population, generations, f.mean_us, f.max_us, f.mean_connections, f.species,
                f.late_species_mean, f.late_species_min, f.late_species_max, 100 * f.elite_share,
                100 * f.crossover_share);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return ribo::GuardedMain("ribo-bench-neat", &Main, argc, argv); }
