#pragma once
// Error types shared by every layer. Bad user input (files, fields, arguments) raises InputError
// with a message that names the file / field and says what was expected; violated numerical
// preconditions (NaN, empty interval, singular matrix) raise NumericError.
#include <stdexcept>
#include <string>

namespace contacto {

/// Bad input from a user: a file, a field, an argument. The message names where and what was expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A numerical precondition does not hold (non-finite value, empty or reversed interval, rank loss).
class NumericError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace contacto
