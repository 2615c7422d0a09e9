// libFuzzer: format detection + open_bag + iteration on arbitrary file bytes (sqlite3, MCAP and
// the ROS 1 path through librosbag). Every problem must surface as BagError or BagIssue.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "io/bag/bag_reader.hpp"
#include "io/rosbag2/format_detect.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)frlio::io::rosbag2::detect_bytes({data, size});
  // One scratch file per fuzzing process (open_bag reads paths).
  const std::string path = "/tmp/frlio_fuzz_io_bag_" + std::to_string(::getpid()) + ".bin";
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    return 0;
  }
  try {
    auto reader = frlio::io::open_bag(path);
    frlio::io::BagMessageView m;
    for (int i = 0; i < 10000 && reader->next(m); ++i) {
      if (!m.topic || (m.data.size() > 0 && m.data.data() == nullptr)) __builtin_trap();
    }
    reader->seek(reader->start_time_ns() + 1);
    (void)reader->next(m);
    (void)reader->issues();
  } catch (const frlio::io::BagError&) {
    // expected for unreadable input
  }
  std::remove(path.c_str());
  return 0;
}
