// SPDX-License-Identifier: MIT
#pragma once
// Error types of the calibration statistics toolkit.

#include <stdexcept>
#include <string>
#include <vector>

namespace tilth::calibration {

// Bad input: a malformed file, an unknown column, a model that cannot be fitted. The message
// says where (file, line, column name) and what was expected; programs report it and exit 1.
class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// The model matrix is rank deficient. aliased_terms names the terms that are linear
// combinations of earlier terms in the model's order.
class AliasError : public InputError {
public:
  AliasError(const std::string& message, std::vector<std::string> aliased)
      : InputError(message), aliased_terms(std::move(aliased)) {}
  std::vector<std::string> aliased_terms;
};

}  // namespace tilth::calibration
