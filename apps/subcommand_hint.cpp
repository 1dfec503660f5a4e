// Did-you-mean for a mistyped subcommand ("rendezvous runn"), which CLI11
// reports only as "A subcommand is required" or an unexpected argument.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/commands.h"
#include "common/text.h"

namespace rendezvous {

std::string SubcommandHint(const CLI::App& app, int argc, char** argv) {
  const CLI::App* level = &app;
  std::string path = "rendezvous";
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') return "";
    const std::vector<const CLI::App*> subcommands = level->get_subcommands([](const CLI::App*) { return true; });
    if (subcommands.empty()) return "";
    std::vector<std::string> names;
    const CLI::App* next = nullptr;
    for (const CLI::App* subcommand : subcommands) {
      names.push_back(subcommand->get_name());
      if (subcommand->get_name() == word) next = subcommand;
    }
    if (!next) {
      std::string list;
      for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
      return "unknown subcommand '" + word + "' of " + path + DidYouMean(word, names) + "; it has " + list;
    }
    path += " " + word;
    level = next;
  }
  return "";
}

}  // namespace rendezvous
