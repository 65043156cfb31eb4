#pragma once
// What the sweep and prepare tests run in place of `granlift run`: a shell
// script standing in for it, the summary it writes, and the study it runs.
#include <filesystem>
#include <fstream>
#include <string>

#include "study/study.hpp"

namespace granlift::test_support {

// Plays `granlift run CASE --out DIR [--resume]`: appends "<case>
// <fresh|resume> <OMP_NUM_THREADS>" to DIR/../../calls.txt, then runs `body`
// (with $out = DIR and $case = its case name).
inline std::filesystem::path write_runner(const std::filesystem::path& dir, const std::string& body) {
  const auto p = dir / "runner.sh";
  std::ofstream(p) << "#!/bin/sh\n"
                      "out=\"$4\"; case=$(basename \"$out\"); mode=fresh\n"
                      "[ \"$1\" = run ] || { echo \"bad args: $*\"; exit 9; }\n"
                      "[ \"$5\" = --resume ] && mode=resume\n"
                      "echo \"$case $mode $OMP_NUM_THREADS\" >> \"$out/../../calls.txt\"\n"
                   << body << "\n";
  std::filesystem::permissions(p, std::filesystem::perms::owner_all);
  return p;
}

// A runner body line: the summary of a finished run.
inline constexpr const char* kWriteSummary =
    "printf '{\"case\": {\"flow\": {\"pressure\": 1000}}, \"measure\": {\"lift\": {\"mean\": 1.5, "
    "\"sem\": 0.1}}}' > \"$out/summary.json\"\n";

// A study of N cases, slips u*_s = 0 .. N - 1.
inline study::Study study_of(int n) {
  std::string values;
  for (int i = 0; i < n; ++i) values += (i ? ", " : "") + std::to_string(i);
  return study::parse_study("[[axis]]\nkey = \"flow.slip_velocity_scaled\"\nvalues = [" + values + "]\n",
                            "s.toml", std::filesystem::temp_directory_path());
}

}  // namespace granlift::test_support
