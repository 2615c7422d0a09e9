// libFuzzer: byte-driven packet streams (times, sizes, jumps) through ScanAccumulator +
// Preprocessor; checks the output invariants (sorted points, bounded scans) on every input.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/input/preprocessor.hpp"
#include "core/input/scan_accumulator.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  frlio::core::AccumulatorParams params;
  params.max_points_per_scan = 5000;
  frlio::core::ScanAccumulator acc(params);
  frlio::core::Preprocessor pre;
  std::vector<frlio::core::AssembledScan> out;
  int64_t t = 1'000'000'000'000;
  size_t i = 0;
  while (i + 4 <= size) {
    int16_t step = 0;
    std::memcpy(&step, data + i, 2);
    const uint8_t n = data[i + 2];
    const uint8_t spacing = data[i + 3];
    i += 4;
    t += static_cast<int64_t>(step) * 100'000;  // ±3.3 s per packet, backwards too
    frlio::core::LidarPacket p;
    p.stamp_ns = t;
    for (int k = 0; k < n && i < size; ++k, ++i) {
      frlio::core::LidarPoint q;
      q.t_ns =
          t + static_cast<int64_t>(k) * spacing * 1000 + (data[i] & 0x80 ? -5'000'000'000LL : 0);
      q.x_m = static_cast<float>(data[i]) * 0.1f;
      q.y_m = 1.0f;
      q.line = data[i] & 7;
      q.tag = data[i];
      p.points.push_back(q);
    }
    acc.add(p, out);
  }
  acc.flush(out);
  for (const auto& s : out) {
    if (s.scan.points.empty() ||
        static_cast<int64_t>(s.scan.points.size()) > params.max_points_per_scan)
      __builtin_trap();
    for (size_t k = 1; k < s.scan.points.size(); ++k) {
      if (s.scan.points[k].t_ns < s.scan.points[k - 1].t_ns) __builtin_trap();
    }
    frlio::core::LidarScan filtered;
    const auto st = pre.process(s.scan, filtered);
    if (st.input !=
        st.invalid + st.line_tag + st.duplicate + st.decimated + st.blind + st.voxel + st.output)
      __builtin_trap();
    if (filtered.end_ns != s.scan.end_ns) __builtin_trap();
  }
  (void)acc.take_events();
  return 0;
}
