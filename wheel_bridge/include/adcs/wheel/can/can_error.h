#pragma once
/// @file
/// Exceptions of the SocketCAN layer. Thrown at set-up only (open, bind, options) and by the
/// blocking test/tool helpers; the periodic loops use the status enums of can_io.h instead.

#include <stdexcept>
#include <string>

namespace adcs::wheel {

/// A SocketCAN operation failed. what() names the operation and gives strerror(errno), e.g.
/// "bind(can0): No such device".
class CanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Nothing arrived within the given time: the bus is slow or quiet, not broken.
class CanTimeout : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace adcs::wheel
