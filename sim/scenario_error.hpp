#pragma once
// The one error type of scenario handling: its message already names the file (or the
// --set argument), the line, the key and what is allowed, ready to print as it is.
#include <stdexcept>
#include <string>

namespace servopneu::sim {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace servopneu::sim
