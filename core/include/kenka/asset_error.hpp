// The one error type for asset files (kite designs, aerodynamic tables): its message
// names the file, the line and the problem, so a user can fix the file.
#pragma once

#include <stdexcept>
#include <string>

namespace kenka {

class AssetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace kenka
