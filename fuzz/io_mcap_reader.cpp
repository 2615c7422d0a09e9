// libFuzzer target: opens the input bytes as an MCAP file (in memory) and reads everything it
// offers: topics, schemas, all messages, a seek and a topic-filtered pass.
#include <cstddef>
#include <cstdint>
#include <span>

#include "io/mcap/mcap_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  frlio::io::McapReadOptions options;
  options.max_chunk_bytes = uint64_t{64} << 20;  // keep allocations inside fuzzer limits
  options.max_active_bytes = uint64_t{128} << 20;
  std::unique_ptr<frlio::io::McapReader> reader;
  try {
    reader = frlio::io::McapReader::open_memory(std::span<const uint8_t>(data, size), "fuzz.mcap",
                                                options);
  } catch (const frlio::io::BagError&) {
    return 0;  // not an MCAP file at all
  }
  uint64_t sink = 0;
  for (const auto& t : reader->topics()) sink += reader->message_definition(t.type).size();
  frlio::io::BagMessageView view;
  while (reader->next(view)) {
    if (!view.data.empty()) sink += view.data[0] + view.data[view.data.size() - 1];
  }
  reader->seek((reader->start_time_ns() / 2) + (reader->end_time_ns() / 2));
  while (reader->next(view)) sink += view.data.size();
  if (!reader->topics().empty()) {
    reader->set_topic_filter({reader->topics().front().name});
    while (reader->next(view)) sink += view.data.size();
  }
  return sink == 0xFFFFFFFFFFFFFFFFull ? 1 : 0;
}
