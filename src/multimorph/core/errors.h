#pragma once
//! The exceptions multimorph throws. Each maps to one documented exit code of the CLI.
#include <stdexcept>
#include <string>

namespace mm {

//! Base of every multimorph error; what() is one line fit for a user.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! A bad argument or option (a caller's mistake, not the data's).
class InvalidInput : public Error {
 public:
  using Error::Error;
};

//! A file that cannot be read or written: missing, unreadable, malformed, unsupported format.
class IoError : public Error {
 public:
  using Error::Error;
};

//! A mesh whose topology or geometry does not suit the operation (open, genus 1, NaN, ...).
class TopologyError : public Error {
 public:
  using Error::Error;
};

//! A numerical method that failed on valid input (a factorization, a non-converging solve).
class SolverError : public Error {
 public:
  using Error::Error;
};

}  // namespace mm
