// Small text helpers shared by the command line, tables and file names.
#pragma once

#include <cctype>
#include <string>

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

}  // namespace rendezvous
