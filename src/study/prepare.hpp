#pragma once
// A study prepared for a batch scheduler (`granlift sweep STUDY --prepare
// DIR`): the same case directories as a local sweep, plus the scripts that
// run them elsewhere (docs/cluster.md):
//   DIR/cases/<name>/case.toml   every case, resolved (as the sweep writes it)
//   DIR/cases.txt                the case names, one a line; Slurm array task i runs line i+1
//   DIR/run_case.sh NAME         one case by the sweep's rules: skip when finished,
//                                resume from a checkpoint, else start fresh
//   DIR/sweep.sbatch             the Slurm job array (`sbatch DIR/sweep.sbatch`)
//   DIR/commands.txt             one `bash DIR/run_case.sh NAME` a line, for GNU parallel
// The runs write where `granlift sweep STUDY --out DIR --gather-only` reads.
#include <filesystem>
#include <string>
#include <vector>

#include "study/study.hpp"

namespace granlift::study {

struct PrepareOptions {
  std::filesystem::path out;     // DIR
  int ranks = 1;                 // MPI ranks per case: `mpirun -np ranks` when > 1
  int threads = 1;               // OpenMP threads per rank (run.threads of every case file)
  std::filesystem::path runner;  // the granlift binary; empty = default_runner()
};

struct PrepareReport {
  int total = 0;
  int finished = 0;   // have summary.json: their tasks skip them
  int to_resume = 0;  // have checkpoint.bin: their tasks continue them
  int to_start = 0;
  // A checkpointed case keeps its case.toml (checkpointed_threads): those
  // whose run.threads differs from --threads, "name (N threads)".
  std::vector<std::string> kept_threads;
};

// The text of DIR/run_case.sh (running `runner`) and of DIR/sweep.sbatch
// (one array task per case of `study`, prepared in the absolute directory
// `dir`).
std::string case_script(const std::filesystem::path& runner, int ranks, int threads);
std::string sbatch_script(const Study& study, const std::filesystem::path& dir, int ranks,
                          int threads);

// Writes DIR as above. Throws StudyError when DIR cannot be used: another
// sweep holds it, it cannot be created, or its absolute path holds a
// character that Slurm's #SBATCH lines or '%' patterns cannot take
// (whitespace, quotes, '%', '\').
PrepareReport prepare_study(const Study& study, const PrepareOptions& opt);

}  // namespace granlift::study
