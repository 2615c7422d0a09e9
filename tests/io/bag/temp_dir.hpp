// Test helper: a fresh directory under the system temp dir, removed at scope exit.
#pragma once

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>

namespace frlio::io::test {

class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};  // test-only: unique names within one process
    path_ = std::filesystem::temp_directory_path() /
            ("frlio_bag_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::string str() const { return path_.string(); }
  [[nodiscard]] std::string operator/(const std::string& name) const {
    return (path_ / name).string();
  }

 private:
  std::filesystem::path path_;
};

/// A CDR payload: header 00 01 00 00 followed by `n` bytes of a pattern seeded by `seed`.
inline std::vector<uint8_t> cdr_payload(size_t n, uint8_t seed) {
  std::vector<uint8_t> data{0x00, 0x01, 0x00, 0x00};
  for (size_t i = 0; i < n; ++i) data.push_back(static_cast<uint8_t>(seed + i * 7));
  return data;
}

}  // namespace frlio::io::test
