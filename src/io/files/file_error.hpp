// Error type of the plain-file readers/writers (TUM, PCD, CSV): the message names file:line or
// offset.
#pragma once

#include <stdexcept>
#include <string>

namespace frlio::io {

/// Thrown at the API edge when a file cannot be opened, written, or parsed. The message always
/// starts with the path, then ":line" (text formats) or " @offset" (binary), then the problem.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace frlio::io
