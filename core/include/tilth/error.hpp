// SPDX-License-Identifier: MIT
#pragma once
#include <stdexcept>
#include <string>

namespace tilth {

// Base of every error the library reports; what() is a complete message for a person.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A plugin could not be loaded or used; the message names the file.
class PluginError : public Error {
 public:
  using Error::Error;
};

// A scene or its values are wrong; the message names file, line, column and key.
class SceneError : public Error {
 public:
  using Error::Error;
};

}  // namespace tilth
