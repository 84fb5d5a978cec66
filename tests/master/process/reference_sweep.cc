// The reference sweep, evaluated in-process through the same core and directory code.
#include "tests/master/process/reference_sweep.h"

#include <filesystem>

#include "master/sweep/sweep_core.h"
#include "master/sweep/sweep_dir.h"
#include "tests/support/subprocess.h"
#include "worker/job/evaluate_job.h"

namespace ribo::testing {

namespace fs = std::filesystem;
namespace pb = ::ribo::v1;

const char kSmallSweep[] = R"(name: "multiprocess"
base_seed: 3
generations: 6
runs_per_treatment: 2
defaults { simulation { steps: 600 } neat { population_size: 16 } }
treatment { name: "a" ribbon { segments: 60 motor_spacing: 10 } }
treatment { name: "b" ribbon { segments: 60 motor_spacing: 30 } }
treatment { name: "c" ribbon { segments: 60 motor_spacing: 10 folding: SELF_AVOIDING } runs: 1 }
treatment { name: "d" ribbon { segments: 60 motor_spacing: 15 } simulation { controller: CPPN_PHASE }
            runs: 1 }
treatment { name: "e" ribbon { segments: 60 motor_spacing: 15 }
            simulation { terrain: ROUGH task: DIRECTED } runs: 1 }
treatment { name: "f" ribbon { segments: 60 motor_spacing: 15 } simulation { terrain: STEPS }
            runs: 1 }
treatment { name: "g" ribbon { segments: 60 motor_spacing: 10 }
            neat { search: NOVELTY graded_rejection: true } runs: 1 }
treatment { name: "h" ribbon { segments: 60 motor_spacing: 10 } neat { search: MAP_ELITES }
            runs: 1 }
treatment { name: "i" ribbon { segments: 60 motor_spacing: 10 }
            neat { search: MAP_ELITES map_elites { admit_rejected: false } } runs: 1 }
)";

std::map<std::string, std::string> ResultFiles(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string relative = fs::relative(entry.path(), dir).string();
    // The database holds each generation's timings, so its bytes differ run to run; its rows
    // are checked against these files by tests/master/process/database_test.py.
    if (!entry.is_regular_file() || relative.starts_with("state") || relative == "endpoint" ||
        relative.starts_with("results.sqlite"))
      continue;
    files[relative] = ReadWholeFile(entry.path().string());
  }
  return files;
}

const std::map<std::string, std::string>& ReferenceFiles() {
  static const std::map<std::string, std::string> files = [] {
    TempDir dir;
    const std::string path = dir.path() + "/reference";
    Result<SweepDir> sweep_dir = SweepDir::Create(path, kSmallSweep);
    Result<SweepPlan> plan = ParseSweep(kSmallSweep, "sweep");
    Result<SweepCore> core = SweepCore::Create(*plan, {}, SweepOptions{});
    while (!core->Done()) {
      while (auto job = core->NextJob()) {
        pb::EvaluationJob message;
        message.ParseFromString(job->job);
        (void)core->Accept(EvaluateJob(message));
        for (const CompletedGeneration& done : core->TakeCompleted()) {
          (void)sweep_dir->WriteGeneration(*plan, done.run, *done.checkpoint);
        }
      }
    }
    (void)sweep_dir->WriteSummary(*plan, core->final_best());
    return ResultFiles(path);
  }();
  return files;
}

std::size_t Checkpoints(const std::string& dir) {
  std::size_t n = 0;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir + "/state", error)) {
    n += entry.path().extension() == ".pb";
  }
  return n;
}

}  // namespace ribo::testing
