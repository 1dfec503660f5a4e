// Small text helpers shared by the command line, tables and file names.
#pragma once

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <string>
#include <vector>

namespace rendezvous {

// ASCII case conversion, e.g. a method name "fbr" as a label "FBR".
inline std::string UpperCase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

inline std::string LowerCase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// A number as people write it: "8", "0.35", "1e-06", not "8.000000".
inline std::string FormatNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

// Edit distance counting single-character insertions, deletions,
// substitutions and swaps of neighbours ("bnech" is one from "bench";
// optimal string alignment).
inline int EditDistance(const std::string& a, const std::string& b) {
  const size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
  for (size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (size_t i = 1; i <= n; ++i) {
    for (size_t j = 1; j <= m; ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

// The candidate closest to `text` if it is close enough to be a typo (at
// most a third of its letters, and at most 3, wrong), else "".
inline std::string ClosestMatch(const std::string& text, const std::vector<std::string>& candidates) {
  std::string best;
  int best_distance = std::min<int>(3, std::max<int>(1, static_cast<int>(text.size()) / 3)) + 1;
  for (const std::string& candidate : candidates) {
    const int distance = EditDistance(text, candidate);
    if (distance < best_distance) {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

// " (did you mean 'X'?)" when some candidate is close to `text`, else "".
inline std::string DidYouMean(const std::string& text, const std::vector<std::string>& candidates) {
  const std::string match = ClosestMatch(text, candidates);
  return match.empty() ? "" : " (did you mean '" + match + "'?)";
}

// One CSV field as RFC 4180 writes it: quoted (with quotes doubled) when it
// holds a comma, a quote or a line break.
inline std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace rendezvous
