#pragma once
/// Errors of swarmdrive. Every message names the file, key or value at fault and what was expected.
/// The CLI maps each kind to a documented exit code (docs/cli.md).
#include <stdexcept>
#include <string>

namespace swarmdrive {

/// Base of every error swarmdrive throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Invalid input: options, config files, snapshot JSON, command line. CLI exit code 2.
class InputError : public Error {
 public:
  using Error::Error;
};

/// A failure while simulating (SUMO raised, the ego vanished, ...). CLI exit code 3.
class SimulationError : public Error {
 public:
  using Error::Error;
};

}  // namespace swarmdrive
