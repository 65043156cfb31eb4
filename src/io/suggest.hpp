#pragma once
// "Did you mean" for a misspelt name: the Levenshtein edit distance and the
// nearest of the allowed names when it is close enough to be a typo.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace granlift::io {

// Fewest single-character insertions, deletions and substitutions that turn
// `a` into `b` (Levenshtein distance).
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate nearest to `s` (the first of equals) when it is plausibly a
// typo, i.e. within max(2, |s|/3) edits; empty otherwise.
std::string closest_match(std::string_view s, const std::vector<std::string_view>& candidates);
std::string closest_match(std::string_view s, const std::vector<std::string>& candidates);

}  // namespace granlift::io
