// Small string helpers: edit distance and "did you mean" suggestions for error messages.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace seer {

// Levenshtein distance (insertions, deletions, substitutions each cost 1).
int EditDistance(std::string_view a, std::string_view b);

// The candidate closest to `word` by edit distance (ties: the first); empty if none.
std::string NearestMatch(std::string_view word, const std::vector<std::string>& candidates);

// "a, b, c"
std::string Join(const std::vector<std::string>& items, std::string_view sep = ", ");

}  // namespace seer
