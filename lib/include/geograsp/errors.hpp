// Exceptions thrown by the geograsp library. The library never prints and
// never exits: bad input and bad configuration become one of these, with a
// one-line message that names the file or the configuration key.
#pragma once

#include <stdexcept>
#include <string>

namespace geograsp {

/// Base class of everything the library throws.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A cloud file that cannot be read: what() is "PATH: problem".
class InputError : public Error {
 public:
  InputError(const std::string& path, const std::string& problem)
      : Error(path + ": " + problem), path_(path), problem_(problem) {}
  const std::string& path() const { return path_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string path_;
  std::string problem_;
};

/// A configuration value that is unknown, of the wrong type or out of range:
/// what() names the key.
class ConfigError : public Error {
 public:
  using Error::Error;
};

}  // namespace geograsp
