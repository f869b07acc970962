// The library's one error model: every failure is a tryon::Error (or a subclass)
// whose message names the input and the problem.
#pragma once

#include <stdexcept>
#include <string>

namespace tryon {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad input from the caller: a mesh, a parameter, a file.
class InputError : public Error {
 public:
  using Error::Error;
};

// A backend failure: no device, out of memory, a failed kernel launch.
class BackendError : public Error {
 public:
  using Error::Error;
};

}  // namespace tryon
