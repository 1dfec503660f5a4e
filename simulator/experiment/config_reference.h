// The config reference: every key of the options table (simulator/experiment/run_config.h)
// with its default, what it accepts and what it means, as a Markdown table.
// docs/configuration.md holds it between markers, and a test keeps the two
// equal: `rendezvous config reference` prints it.
#pragma once

#include <string>
#include <vector>

namespace rendezvous {

// Throws std::logic_error naming a key of the table without a meaning here,
// or a meaning of no key.
std::string ConfigReferenceMarkdown();

// The keys with a meaning but no option, and the options without one (both
// empty when the reference is complete).
std::vector<std::string> KeysWithoutMeaning();
std::vector<std::string> MeaningsWithoutKey();

}  // namespace rendezvous
