// Read-only memory mapping of a whole file (POSIX mmap), so readers can hand out zero-copy views.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace frlio::io::mcap {

class MappedFile {
 public:
  /// Maps `path` read-only. Throws BagError when it is missing, not a regular file or unmappable.
  /// An empty file maps to an empty span.
  explicit MappedFile(const std::string& path);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  [[nodiscard]] std::span<const uint8_t> bytes() const { return {data_, size_}; }

 private:
  const uint8_t* data_ = nullptr;
  size_t size_ = 0;
};

}  // namespace frlio::io::mcap
