// libFuzzer target: the TUM, CSV and PCD readers on arbitrary bytes (written to a temp file,
// since the readers take paths). Any exception other than FileError is a bug; so is a crash.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "io/files/csv.hpp"
#include "io/files/file_error.hpp"
#include "io/files/pcd.hpp"
#include "io/files/tum.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = "/tmp/fuzz_io_files_" + std::to_string(::getpid());
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    (void)frlio::io::read_tum_lenient(path);
  } catch (const frlio::io::FileError&) {
  }
  try {
    (void)frlio::io::read_csv(path);
  } catch (const frlio::io::FileError&) {
  }
  try {
    (void)frlio::io::read_pcd(path);
  } catch (const frlio::io::FileError&) {
  }
  frlio::io::TumPose pose;
  (void)frlio::io::parse_tum_line(std::string(reinterpret_cast<const char*>(data), size), pose);
  std::remove(path.c_str());
  return 0;
}
