// The bulk CustomMsg point decode (one copy loop) against the per-field decode it replaces: the
// same message, result, offset, field path and problem text on random and corrupted inputs, in
// CDR (both byte orders) and ROS 1.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "io/codec/cdr.hpp"
#include "io/codec/ros1.hpp"
#include "io/codec/wire_visitors.hpp"

namespace frlio::io::codec {
namespace {

using Bytes = std::vector<uint8_t>;
using detail::Dialect;

// decode_cdr / decode_ros1 with the bulk path switched on or off.
template <Dialect D>
DecodeResult decode_with(std::span<const uint8_t> bytes, msg::CustomMsg& out, bool bulk) {
  WireReader r = D == Dialect::kCdr ? open_cdr(bytes) : WireReader(bytes, kRos1Layout);
  if (!r.ok()) return r.result();
  detail::DecodeVisitor<D> v(r, bulk);
  v.decode(out);
  if (r.finish(D == Dialect::kCdr ? 3 : 0)) return check_consistency(out);
  DecodeResult result = r.result();
  if (!v.failed_path().empty()) result.field = v.failed_path();
  return result;
}

// Field-wise equality by bit pattern (NaN payloads must match too; operator== says NaN != NaN).
bool same_bits(const msg::CustomMsg& a, const msg::CustomMsg& b) {
  if (a.header != b.header || a.timebase != b.timebase || a.point_num != b.point_num ||
      a.lidar_id != b.lidar_id || a.rsvd != b.rsvd || a.points.size() != b.points.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const msg::CustomPoint& p = a.points[i];
    const msg::CustomPoint& q = b.points[i];
    if (p.offset_time != q.offset_time ||
        std::bit_cast<uint32_t>(p.x) != std::bit_cast<uint32_t>(q.x) ||
        std::bit_cast<uint32_t>(p.y) != std::bit_cast<uint32_t>(q.y) ||
        std::bit_cast<uint32_t>(p.z) != std::bit_cast<uint32_t>(q.z) ||
        p.reflectivity != q.reflectivity || p.tag != q.tag || p.line != q.line) {
      return false;
    }
  }
  return true;
}

msg::CustomMsg random_message(std::mt19937& rng) {
  msg::CustomMsg m;
  m.header.stamp.sec = static_cast<int32_t>(rng());
  m.header.stamp.nanosec = rng() % 1'000'000'000u;
  m.header.frame_id = std::string(rng() % 13, 'f');  // varies the padding before timebase
  m.timebase = (uint64_t{rng()} << 32) | rng();
  m.lidar_id = static_cast<uint8_t>(rng());
  m.rsvd = {static_cast<uint8_t>(rng()), 0, static_cast<uint8_t>(rng())};
  m.points.resize(rng() % 200);
  for (msg::CustomPoint& p : m.points) {
    p.offset_time = rng();
    p.x = std::bit_cast<float>(static_cast<uint32_t>(rng()));  // any bits: NaN, Inf, denormals
    p.y = std::bit_cast<float>(static_cast<uint32_t>(rng()));
    p.z = std::bit_cast<float>(static_cast<uint32_t>(rng()));
    p.reflectivity = static_cast<uint8_t>(rng());
    p.tag = static_cast<uint8_t>(rng());
    p.line = static_cast<uint8_t>(rng());
  }
  m.point_num = rng() % 8 == 0 ? static_cast<uint32_t>(rng() % 300)  // inconsistent
                               : static_cast<uint32_t>(m.points.size());
  return m;
}

Bytes encode(const msg::CustomMsg& m, Dialect d, Endian e) {
  return d == Dialect::kCdr ? encode_cdr(m, e) : encode_ros1(m);
}

// Decodes `bytes` both ways and checks they agree in everything; returns the bulk result.
template <Dialect D>
DecodeResult expect_same(const Bytes& bytes, const std::string& what) {
  msg::CustomMsg fast, generic;
  const DecodeResult a = decode_with<D>(bytes, fast, true);
  const DecodeResult b = decode_with<D>(bytes, generic, false);
  EXPECT_EQ(a.error, b.error) << what;
  EXPECT_EQ(a.offset, b.offset) << what;
  EXPECT_EQ(a.field, b.field) << what;
  EXPECT_EQ(a.problem, b.problem) << what;
  EXPECT_TRUE(same_bits(fast, generic)) << what;
  return a;
}

template <Dialect D>
void run_corruption_suite(Endian e, int messages) {
  std::mt19937 rng(D == Dialect::kCdr ? 17u + static_cast<unsigned>(e) : 99u);
  int decoded_ok = 0, failed = 0;
  for (int k = 0; k < messages; ++k) {
    const msg::CustomMsg m = random_message(rng);
    const Bytes good = encode(m, D, e);
    // Intact: decodes (ok or inconsistent) and round-trips through the public decoder too.
    const DecodeResult r = expect_same<D>(good, "intact");
    EXPECT_TRUE(r.ok() || r.error == DecodeError::kInconsistent) << r.message();
    msg::CustomMsg pub;
    const DecodeResult rp = D == Dialect::kCdr ? decode_cdr(good, pub) : decode_ros1(good, pub);
    EXPECT_EQ(rp.error, r.error);
    EXPECT_TRUE(same_bits(pub, m));
    // Truncated at random lengths (and right at the end of the point block).
    for (int t = 0; t < 20; ++t) {
      const std::size_t len = t == 0 ? good.size() - 1 : rng() % good.size();
      const Bytes cut(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(len));
      failed += !expect_same<D>(cut, "truncated to " + std::to_string(len)).ok();
    }
    // Random byte flips anywhere, including the point count and the header.
    for (int t = 0; t < 20; ++t) {
      Bytes bad = good;
      for (int f = 0; f <= t % 3; ++f)
        bad[rng() % bad.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
      decoded_ok += expect_same<D>(bad, "flipped").ok();
    }
    // Trailing bytes: up to 3 are DDS padding in CDR, none are allowed in ROS 1.
    for (std::size_t extra = 1; extra <= 5; ++extra) {
      Bytes longer = good;
      longer.resize(good.size() + extra, 0xAB);
      (void)expect_same<D>(longer, "trailing " + std::to_string(extra));
    }
  }
  EXPECT_GT(failed, 0);      // the corruptions did exercise the error paths
  EXPECT_GT(decoded_ok, 0);  // and some survived decoding (flips inside point values)
}

TEST(CustomPointsBulkDecode, CdrLittleEndianEqualsFieldwise) {
  run_corruption_suite<Dialect::kCdr>(Endian::kLittle, 150);
}

TEST(CustomPointsBulkDecode, CdrBigEndianEqualsFieldwise) {
  run_corruption_suite<Dialect::kCdr>(Endian::kBig, 60);
}

TEST(CustomPointsBulkDecode, Ros1EqualsFieldwise) {
  run_corruption_suite<Dialect::kRos1>(Endian::kLittle, 150);
}

// A count that claims one point more than the bytes hold: the bulk path must decline and the
// per-field path name the element that runs out.
TEST(CustomPointsBulkDecode, ShortPointBlockNamesTheFailingElement) {
  msg::CustomMsg m;
  m.header.frame_id = "livox_frame";
  m.points.resize(5);
  m.point_num = 5;
  Bytes b = encode_cdr(m);
  b.resize(b.size() - 3);  // last point loses its tag and line... and reflectivity
  msg::CustomMsg out;
  const DecodeResult r = decode_cdr(b, out);
  EXPECT_EQ(r.error, DecodeError::kTruncated);
  EXPECT_EQ(r.field, "points[4].reflectivity");
  (void)expect_same<Dialect::kCdr>(b, "short block");
}

}  // namespace
}  // namespace frlio::io::codec
