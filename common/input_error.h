// The one exception type for bad user input (config, map, CLI, wire data).
// Its message is a complete one-line diagnostic naming the file, key and value;
// `main` prints it and exits with code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace rendezvous {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace rendezvous
