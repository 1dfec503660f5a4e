// JSON from users and from disk (configs, campaigns, results). Two limits
// are checked while parsing, before anything is built from the text: nesting
// deeper than kMaxJsonDepth (a hostile file would otherwise exhaust the
// stack of whatever walks the value) and a key given twice in one object
// (which would silently keep one of the two). Both are InputErrors naming
// the source.
#pragma once

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/input_error.h"

namespace rendezvous {

inline constexpr int kMaxJsonDepth = 64;

// `input` is anything nlohmann::json::parse takes (a string, a stream). Text
// that is not JSON gives a discarded value (is_discarded()), for the caller
// to word the error or to take the text as a bare string.
template <typename Input>
nlohmann::json ParseJsonChecked(Input&& input, const std::string& source) {
  using nlohmann::json;
  std::vector<std::set<std::string>> keys;  // One per open object or array.
  const json::parser_callback_t check = [&](int depth, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        if (depth >= kMaxJsonDepth) {
          throw InputError(source + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        }
        keys.emplace_back();
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!keys.empty()) keys.pop_back();
        break;
      case json::parse_event_t::key:
        if (!keys.empty() && !keys.back().insert(parsed.get<std::string>()).second) {
          throw InputError(source + ": key '" + parsed.get<std::string>() + "' appears twice in one object");
        }
        break;
      case json::parse_event_t::value:
        break;
    }
    return true;
  };
  return json::parse(std::forward<Input>(input), check, /*allow_exceptions=*/false);
}

// The JSON file at `path`; `what` names it in errors ("config file").
// Missing, unreadable, a directory or not JSON: an InputError naming it.
inline nlohmann::json ReadJsonFile(const std::string& path, const std::string& what) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) throw InputError(path + ": is a directory, not a " + what);
  std::ifstream file(path);
  if (!file) throw InputError(path + ": cannot open " + what);
  nlohmann::json value = ParseJsonChecked(file, path);
  if (value.is_discarded()) throw InputError(path + ": not valid JSON");
  return value;
}

}  // namespace rendezvous
