// The one exception root of the library. Set-up code (parsing, model loading, validation) throws a
// subclass of compliant::Error with a message that says where and what was expected; the real-time cycle
// never throws (it returns a status and counts faults). Catch compliant::Error to catch everything the
// library raises, or a subclass where the reaction differs (a bad file vs. a bad trajectory).
#pragma once

#include <stdexcept>

namespace compliant {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A constructor or set-up call got a value outside its domain (a size, a sign, a non-positive period).
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

}  // namespace compliant
