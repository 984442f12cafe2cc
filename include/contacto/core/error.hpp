#pragma once
// Error types shared by every layer, in three tiers:
//  - InputError: bad user input (files, fields, arguments, settings); the message names the file /
//    field and says what was expected. The CLI reports it and exits with code 2.
//  - NumericError: a numerical precondition does not hold (NaN, empty interval, singular matrix).
//  - LogicError: a broken invariant, i.e. a bug in the calling code (sizes that do not match
//    between two components, an index out of range, a call in the wrong order). Never caused by a
//    user's file; it is a std::logic_error so that it is not mistaken for bad input.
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

/// A broken invariant: programmer misuse of an API, not bad input.
class LogicError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace contacto
