#pragma once
// Evaluating claims against a study directory: DIR/results.csv (per case),
// DIR/fits.csv (per data set), DIR/fluid/fluid.csv (the fluid analogue).
// Per claim: granlift's value +- SE, the verdict and, for a claim that
// cannot be judged yet, what is missing (cases with their particle-steps,
// columns, tables).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "report/claims.hpp"
#include "report/expression.hpp"
#include "report/table.hpp"
#include "study/study.hpp"

namespace granlift::report {

struct StudyData {
  std::filesystem::path dir;
  std::optional<Table> results, fits, fluid;
  std::optional<study::Study> study;  // the study that made DIR, when known
  std::string study_note;             // where the study came from, or why there is none
};

// Reads the tables of DIR. The study is `study_file` when given, else the
// file named by DIR/study.json's "source" when it still exists, else none
// (then the cases a claim needs are those results.csv lists). Throws
// TableError for a malformed table and study::StudyError for a bad study.
StudyData load_study_data(const std::filesystem::path& dir,
                          const std::filesystem::path& study_file = {});

enum class Verdict { Pass, Fail, NotRun, NotMeasurableYet };
const char* to_string(Verdict v);

struct NeededCase {
  std::string name;
  std::string status;         // done, pending, failed, ..., "absent" (no directory)
  double particle_steps = 0;  // estimate (study::estimate_cost); 0 = unknown
  std::string overrides;      // how the study makes it (for display)
};

struct Item {
  std::string label;  // which row or pair
  Measured m;
  bool consistent = true;
};

struct ClaimResult {
  const Claim* claim = nullptr;
  Verdict verdict = Verdict::NotRun;
  std::optional<Measured> value;  // granlift's value (the reduced one)
  std::string value_label;        // which row/pair/bucket gave it
  std::vector<Item> items;        // every row/pair/bucket
  std::vector<std::string> reasons;  // why not run; problems met
  int needed = 0;                    // cases the claim needs
  std::vector<NeededCase> missing;   // those not done
  double missing_particle_steps = 0;
  bool partial = false;  // a value from some of the needed cases only
};

// True when v +- sigma*se reaches the band [lo, hi].
bool consistent(const Measured& v, double lo, double hi, double sigma);

std::vector<ClaimResult> evaluate(const ClaimsFile& claims, const StudyData& data);

}  // namespace granlift::report
