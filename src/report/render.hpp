#pragma once
// The report pages: a self-contained HTML page (figures embedded as base64
// PNG, no external src/href) and a Markdown version of the same tables.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "report/evaluate.hpp"

namespace granlift::report {

// Figure name (the part of the file name before the first '_', e.g.
// "fig12a" for fig12a_rotation.png) -> PNG file, for the PNGs in `dir`.
std::map<std::string, std::filesystem::path> find_figures(const std::filesystem::path& dir);

struct PageInputs {
  const ClaimsFile* claims = nullptr;
  const StudyData* data = nullptr;
  const std::vector<ClaimResult>* results = nullptr;
  std::map<std::string, std::filesystem::path> figures;  // name -> PNG
  std::string figures_note;                              // where they came from
  std::string stamp;  // when, by which build and by which command the page was made
};

std::string render_html(const PageInputs& in);
// `md_dir` is where report.md goes: figures are linked relative to it when
// `link_figures` (they stay on disk), else only named.
std::string render_markdown(const PageInputs& in, const std::filesystem::path& md_dir,
                            bool link_figures);

std::string base64(const std::string& bytes);
// "1.23e+11" style, or "unknown" for 0.
std::string particle_steps_text(double ps);

}  // namespace granlift::report
