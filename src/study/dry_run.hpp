#pragma once
// `granlift sweep --dry-run`: what a study would run and what it costs.
#include <filesystem>
#include <iosfwd>

#include "study/study.hpp"

namespace granlift::study {

// The dry-run table: name, overrides, particles, steps, particle-steps and
// estimated time per case, and the total. With `out_dir` (a sweep's DIR),
// also each case's status there and what is left to run.
void print_dry_run(const Study& study, double rate, std::ostream& out,
                   const std::filesystem::path& out_dir = {});

}  // namespace granlift::study
