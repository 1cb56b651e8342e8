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
/// It carries where the input came from (source: a file, or "command line"), the key at fault
/// ("sim.duration") and the message, so that code which names the input differently (a sweep
/// naming its sweep file) changes fields, never message text. what() is
/// "<source>: <key>: <message>", each part left out when empty.
class InputError : public Error {
 public:
  /// An error whose message names its file, key and value itself (source and key empty).
  explicit InputError(const std::string& message) : Error(message), message_(message) {}
  InputError(std::string source, std::string key, std::string message)
      : Error(compose(source, key, message)),
        source_(std::move(source)),
        key_(std::move(key)),
        message_(std::move(message)) {}

  /// The file the input came from, or "command line"; empty if the message names it itself.
  const std::string& source() const noexcept { return source_; }
  /// The key at fault ("sim.duration"); empty if none or named in the message.
  const std::string& key() const noexcept { return key_; }
  /// What is wrong, without source and key ("must be > 0 s, got -1").
  const std::string& message() const noexcept { return message_; }

  /// The same error read from `source` (key and message kept; an error that already has a
  /// source keeps its whole text as the message: "<source>: <what()>").
  InputError with_source(std::string source) const {
    if (!source_.empty()) return {std::move(source), "", what()};
    return {std::move(source), key_, message_};
  }

  /// "<source>: <key>: <message>", each part left out when empty.
  static std::string compose(const std::string& source, const std::string& key,
                             const std::string& message) {
    std::string s = source;
    for (const std::string* part : {&key, &message}) {
      if (part->empty()) continue;
      if (!s.empty()) s += ": ";
      s += *part;
    }
    return s;
  }

 private:
  std::string source_;
  std::string key_;
  std::string message_;
};

/// A failure while simulating (SUMO raised, the ego vanished, ...). CLI exit code 3.
class SimulationError : public Error {
 public:
  using Error::Error;
};

}  // namespace swarmdrive
