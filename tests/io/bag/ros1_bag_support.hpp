// Test helpers for ROS 1 bags: an independent walk of an intact bag's top-level records (to
// place cuts at record boundaries and to count the messages of each chunk from the bag's own
// index), reading everything a reader yields, cutting files and checking what a cut file yields.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

#include "io/bag/bag_reader.hpp"

namespace frlio::io::test {

inline std::vector<uint8_t> read_all_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_prefix(const std::string& path, const std::vector<uint8_t>& bytes,
                         size_t length) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(length));
}

/// A top-level record of an intact bag.
struct TopRecord {
  size_t offset = 0;
  size_t header_at = 0;
  size_t data_at = 0;
  size_t end = 0;
  uint8_t op = 0;
  uint32_t index_count = 0;  ///< op 4 (index data): messages of one connection in the chunk before
};

inline uint32_t le32(const std::vector<uint8_t>& b, size_t at) {
  return uint32_t{b[at]} | (uint32_t{b[at + 1]} << 8) | (uint32_t{b[at + 2]} << 16) |
         (uint32_t{b[at + 3]} << 24);
}

/// Trusts the file (only for the intact real bags).
inline std::vector<TopRecord> top_records(const std::vector<uint8_t>& b) {
  std::vector<TopRecord> records;
  for (size_t pos = 13; pos + 4 <= b.size();) {
    TopRecord r;
    r.offset = pos;
    r.header_at = pos + 4;
    const size_t header_len = le32(b, pos);
    for (size_t f = r.header_at; f < r.header_at + header_len;) {
      const size_t len = le32(b, f);
      const std::string field(reinterpret_cast<const char*>(&b[f + 4]), len);
      if (field.rfind("op=", 0) == 0) r.op = static_cast<uint8_t>(field[3]);
      if (field.rfind("count=", 0) == 0) r.index_count = le32(b, f + 4 + 6);
      f += 4 + len;
    }
    r.data_at = r.header_at + header_len + 4;
    r.end = r.data_at + le32(b, r.header_at + header_len);
    records.push_back(r);
    pos = r.end;
  }
  return records;
}

/// Messages in chunks that end at or before `cut`, counted from the index records (op 4) that
/// follow each chunk.
inline uint64_t messages_in_complete_chunks(const std::vector<TopRecord>& records, size_t cut) {
  uint64_t n = 0;
  bool chunk_complete = false;
  for (const TopRecord& r : records) {
    if (r.op == 0x05) chunk_complete = r.end <= cut;
    if (r.op == 0x04 && chunk_complete) n += r.index_count;
  }
  return n;
}

struct ReadMessage {
  std::string topic;
  int64_t time_ns = 0;
  std::vector<uint8_t> data;
  bool operator==(const ReadMessage&) const = default;
};

inline std::vector<ReadMessage> read_messages(BagReader& reader, size_t limit = SIZE_MAX) {
  std::vector<ReadMessage> out;
  for (BagMessageView m; out.size() < limit && reader.next(m);) {
    out.push_back({m.topic->name, m.log_time_ns, {m.data.begin(), m.data.end()}});
  }
  return out;
}

/// (a) no crash, (b) at least the messages of the complete chunks before the cut, every one of
/// them identical to the intact bag's, (c) an issue naming the file, offset and problem.
inline void expect_cut_reads_its_prefix(const std::string& path, const std::vector<uint8_t>& bytes,
                                        const std::vector<TopRecord>& records,
                                        const std::vector<ReadMessage>& intact, size_t cut,
                                        const std::string& tmp) {
  SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + path);
  const std::string f = tmp + "/cut_" + std::to_string(cut) + ".bag";
  write_prefix(f, bytes, cut);
  const uint64_t complete = messages_in_complete_chunks(records, cut);
  try {
    auto r = open_bag(f);
    const std::vector<ReadMessage> got = read_messages(*r);
    EXPECT_GE(got.size(), complete);
    for (const ReadMessage& m : got) {
      ASSERT_TRUE(std::binary_search(intact.begin(), intact.end(), m,
                                     [](const ReadMessage& a, const ReadMessage& b) {
                                       return std::tie(a.time_ns, a.topic, a.data) <
                                              std::tie(b.time_ns, b.topic, b.data);
                                     }))
          << m.topic << " @" << m.time_ns;
    }
    ASSERT_FALSE(r->issues().empty());
    for (const BagIssue& i : r->issues()) EXPECT_EQ(i.file, f);
    if (cut < records.back().end) {
      const bool has_offset =
          std::any_of(r->issues().begin(), r->issues().end(),
                      [&](const BagIssue& i) { return i.offset > 0 && i.offset <= cut; });
      EXPECT_TRUE(has_offset);
    }
  } catch (const BagError& e) {
    // Only when nothing at all is readable.
    EXPECT_EQ(complete, 0u);
    EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no message could be read"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove(f);
}

inline std::vector<ReadMessage> sorted_intact(const std::string& path) {
  auto r = open_bag(path);
  std::vector<ReadMessage> all = read_messages(*r);
  std::sort(all.begin(), all.end(), [](const ReadMessage& a, const ReadMessage& b) {
    return std::tie(a.time_ns, a.topic, a.data) < std::tie(b.time_ns, b.topic, b.data);
  });
  return all;
}

}  // namespace frlio::io::test
