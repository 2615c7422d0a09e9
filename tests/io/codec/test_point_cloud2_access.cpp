// PointCloud2View: vendor layouts (Velodyne, Ouster, Hesai, Livox), datatype conversion,
// big-endian data, validation; build_point_cloud2.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "io/codec/cdr.hpp"
#include "io/codec/point_cloud2_access.hpp"
#include "sample_messages.hpp"

namespace frlio::io::codec {
namespace {

using msg::PointField;

/// Writes `v` as `datatype` at `dst` in the requested byte order.
void put(uint8_t* dst, uint8_t datatype, double v, bool big) {
  uint8_t tmp[8];
  std::size_t n = datatype_size(datatype);
  auto store = [&](auto x) { std::memcpy(tmp, &x, sizeof(x)); };
  switch (datatype) {
    case PointField::kInt8:
      store(static_cast<int8_t>(v));
      break;
    case PointField::kUint8:
      store(static_cast<uint8_t>(v));
      break;
    case PointField::kInt16:
      store(static_cast<int16_t>(v));
      break;
    case PointField::kUint16:
      store(static_cast<uint16_t>(v));
      break;
    case PointField::kInt32:
      store(static_cast<int32_t>(v));
      break;
    case PointField::kUint32:
      store(static_cast<uint32_t>(v));
      break;
    case PointField::kFloat32:
      store(static_cast<float>(v));
      break;
    default:
      store(v);
      break;
  }
  const bool swap = big != (std::endian::native == std::endian::big);
  for (std::size_t i = 0; i < n; ++i) dst[i] = swap ? tmp[n - 1 - i] : tmp[i];
}

/// Builds a cloud with `fields`; value(i, field_index) gives each point's values.
template <class F>
msg::PointCloud2 make_cloud(std::vector<PointField> fields, uint32_t point_step, uint32_t n,
                            F value, bool big = false,
                            int64_t stamp_ns = 1'700'000'000'000'000'000) {
  msg::PointCloud2 c;
  c.header = msg::Header{msg::Time::from_ns(stamp_ns), "lidar"};
  c.height = 1;
  c.width = n;
  c.fields = std::move(fields);
  c.is_bigendian = big;
  c.point_step = point_step;
  c.row_step = point_step * n;
  c.data.assign(c.row_step, 0);
  for (uint32_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < c.fields.size(); ++k) {
      put(c.data.data() + i * point_step + c.fields[k].offset, c.fields[k].datatype, value(i, k),
          big);
    }
  }
  return c;
}

constexpr int64_t kStamp = 1'700'000'000'000'000'000;

TEST(PointCloud2Access, VelodyneRelativeSecondsTime) {
  auto c =
      make_cloud({{"x", 0, PointField::kFloat32, 1},
                  {"y", 4, PointField::kFloat32, 1},
                  {"z", 8, PointField::kFloat32, 1},
                  {"intensity", 12, PointField::kFloat32, 1},
                  {"ring", 16, PointField::kUint16, 1},
                  {"time", 18, PointField::kFloat32, 1}},
                 22, 3, [](uint32_t i, std::size_t k) {
                   const double v[] = {1.0 + i, 2.0, -3.0, 50.0 + i, double(i % 16), 0.025 * i};
                   return v[k];
                 });
  PointCloud2View v(c);
  ASSERT_TRUE(v.ok()) << v.status().message();
  EXPECT_EQ(v.size(), 3u);
  EXPECT_EQ(v.x(2), 3.f);
  EXPECT_EQ(v.z(0), -3.f);
  ASSERT_TRUE(v.intensity_field());
  EXPECT_EQ(v.read(*v.intensity_field(), 1), 51.0);
  ASSERT_TRUE(v.ring_field());
  EXPECT_EQ(v.ring_field()->name, "ring");
  const PointTimeField tf = v.time_field();
  EXPECT_EQ(tf.field.name, "time");
  EXPECT_EQ(tf.base, PointTimeBase::kRelative);
  // float32(0.05) s = 0.0500000007 s -> 50'000'001 ns after the stamp.
  EXPECT_EQ(*v.point_time_ns(tf, 2, kStamp), kStamp + std::llround(double(0.05f) * 1e9));
}

TEST(PointCloud2Access, OusterRelativeNanosecondsTAndReflectivity) {
  auto c = make_cloud({{"x", 0, PointField::kFloat32, 1},
                       {"y", 4, PointField::kFloat32, 1},
                       {"z", 8, PointField::kFloat32, 1},
                       {"t", 20, PointField::kUint32, 1},
                       {"reflectivity", 24, PointField::kUint16, 1},
                       {"ring", 26, PointField::kUint8, 1}},
                      48, 2, [](uint32_t i, std::size_t k) {
                        const double v[] = {0.5, -0.5, 1.0, 48828.0 * i + 7, 300.0, 127.0};
                        return v[k];
                      });
  PointCloud2View v(c);
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(v.intensity_field()->name, "reflectivity");
  EXPECT_EQ(v.read(*v.intensity_field(), 0), 300.0);
  const PointTimeField tf = v.time_field();
  EXPECT_EQ(tf.field.name, "t");
  EXPECT_EQ(*v.point_time_ns(tf, 1, kStamp), kStamp + 48835);
}

TEST(PointCloud2Access, HesaiAbsoluteSecondsTimestamp) {
  const double t0 = 1700000000.123456;
  auto c = make_cloud({{"x", 0, PointField::kFloat32, 1},
                       {"y", 4, PointField::kFloat32, 1},
                       {"z", 8, PointField::kFloat32, 1},
                       {"intensity", 12, PointField::kFloat32, 1},
                       {"timestamp", 16, PointField::kFloat64, 1},
                       {"ring", 24, PointField::kUint16, 1}},
                      26, 2, [&](uint32_t i, std::size_t k) {
                        const double v[] = {1, 2, 3, 4, t0 + 1e-5 * i, 31};
                        return v[k];
                      });
  PointCloud2View v(c);
  const PointTimeField tf = v.time_field();
  EXPECT_EQ(tf.base, PointTimeBase::kAbsolute);
  EXPECT_EQ(tf.scale_to_ns, 1e9);
  // float64 seconds near 1.7e9 resolve to ~240 ns.
  EXPECT_NEAR(double(*v.point_time_ns(tf, 1, 0)), (t0 + 1e-5) * 1e9, 500.0);
}

TEST(PointCloud2Access, LivoxPointStep26AbsoluteNanoseconds) {
  const double t0 = 1.7e18 + 123456.0;
  auto c = make_cloud({{"x", 0, PointField::kFloat32, 1},
                       {"y", 4, PointField::kFloat32, 1},
                       {"z", 8, PointField::kFloat32, 1},
                       {"intensity", 12, PointField::kFloat32, 1},
                       {"tag", 16, PointField::kUint8, 1},
                       {"line", 17, PointField::kUint8, 1},
                       {"timestamp", 18, PointField::kFloat64, 1}},
                      26, 2, [&](uint32_t i, std::size_t k) {
                        const double v[] = {10, 20, 30, 99, 0x10, 3, t0 + 2048.0 * i};
                        return v[k];
                      });
  PointCloud2View v(c);
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(v.ring_field()->name, "line");
  EXPECT_EQ(v.read(*v.ring_field(), 1), 3.0);
  const PointTimeField tf = v.time_field();
  EXPECT_EQ(tf.base, PointTimeBase::kAbsolute);
  EXPECT_EQ(tf.scale_to_ns, 1.0);
  EXPECT_EQ(*v.point_time_ns(tf, 1, 0), static_cast<int64_t>(t0 + 2048.0));
}

TEST(PointCloud2Access, LivoxOffsetTimeAndFastLioUnitOverride) {
  auto c = make_cloud({{"x", 0, PointField::kFloat32, 1},
                       {"y", 4, PointField::kFloat32, 1},
                       {"z", 8, PointField::kFloat32, 1},
                       {"offset_time", 12, PointField::kUint32, 1}},
                      16, 2, [](uint32_t i, std::size_t k) { return k == 3 ? 1000.0 * i : 1.0; });
  PointCloud2View v(c);
  const PointTimeField tf = v.time_field();
  EXPECT_EQ(tf.field.name, "offset_time");
  EXPECT_EQ(*v.point_time_ns(tf, 1, kStamp), kStamp + 1000);
  // FAST-LIO timestamp_unit = 2 (µs) on the same field: 1000 µs.
  PointTimePolicy p;
  p.mode = PointTimePolicy::Mode::kRelativeUnit;
  p.unit = TimeUnit::kMicroseconds;
  const PointTimeField tu = v.time_field(p);
  EXPECT_EQ(*v.point_time_ns(tu, 1, kStamp), kStamp + 1'000'000);
  p.mode = PointTimePolicy::Mode::kIgnore;
  EXPECT_EQ(v.time_field(p).base, PointTimeBase::kNone);
  EXPECT_EQ(*v.point_time_ns(v.time_field(p), 1, kStamp), kStamp);
}

TEST(PointCloud2Access, BigEndianAndOddDatatypesConvert) {
  std::vector<PointField> f = {{"x", 0, PointField::kFloat64, 1},
                               {"y", 8, PointField::kInt16, 1},
                               {"z", 10, PointField::kInt8, 1},
                               {"intensity", 11, PointField::kUint32, 1},
                               {"time", 15, PointField::kInt32, 1}};
  auto value = [](uint32_t i, std::size_t k) {
    const double v[] = {-1.25 * (i + 1), -300.0, -7.0, 4000000000.0, -5.0};
    return v[k];
  };
  for (bool big : {false, true}) {
    auto c = make_cloud(f, 19, 2, value, big);
    PointCloud2View v(c);
    ASSERT_TRUE(v.ok());
    EXPECT_EQ(v.x(1), -2.5f) << big;
    EXPECT_EQ(v.y(0), -300.f);
    EXPECT_EQ(v.z(0), -7.f);
    EXPECT_EQ(v.read(*v.intensity_field(), 0), 4000000000.0);
    EXPECT_EQ(*v.point_time_ns(v.time_field(), 0, kStamp), kStamp - 5'000'000'000);
  }
}

TEST(PointCloud2Access, OrganisedCloudHonoursRowStepPadding) {
  auto c = make_cloud({{"x", 0, PointField::kFloat32, 1},
                       {"y", 4, PointField::kFloat32, 1},
                       {"z", 8, PointField::kFloat32, 1}},
                      12, 4, [](uint32_t i, std::size_t) { return double(i); });
  // Re-pack as 2 rows of 2 points with 4 padding bytes per row.
  msg::PointCloud2 o = c;
  o.height = 2;
  o.width = 2;
  o.row_step = 28;
  o.data.assign(56, 0xEE);
  for (int r = 0; r < 2; ++r) std::memcpy(o.data.data() + r * 28, c.data.data() + r * 24, 24);
  PointCloud2View v(o);
  ASSERT_TRUE(v.ok()) << v.status().message();
  ASSERT_EQ(v.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(v.x(i), float(i));
}

TEST(PointCloud2Access, ValidationErrors) {
  msg::PointCloud2 c = test::make_sample<msg::PointCloud2>();  // x, y only
  EXPECT_EQ(PointCloud2View(c).status().field, "fields");
  EXPECT_EQ(PointCloud2View(c).size(), 0u);
  c.fields.push_back({"z", 6, PointField::kFloat32, 1});  // 6 + 4 > point_step 8
  EXPECT_FALSE(PointCloud2View(c).ok());
  c.fields.back() = {"z", 4, 99, 1};  // unknown datatype
  EXPECT_FALSE(PointCloud2View(c).ok());
  c.fields.back() = {"z", 4, PointField::kFloat32, 1};
  EXPECT_TRUE(PointCloud2View(c).ok());
  c.data.pop_back();
  EXPECT_EQ(PointCloud2View(c).status().field, "data");
  c.data.push_back(0);
  c.row_step = 4;
  EXPECT_EQ(PointCloud2View(c).status().field, "row_step");
  c.row_step = 16;
  c.width = 0xFFFFFFFFu;  // width * point_step beyond 32 bits
  EXPECT_FALSE(PointCloud2View(c).ok());
}

TEST(PointCloud2Builder, XyziAndTimeRoundTripThroughCdr) {
  const std::vector<XyziPoint> pts = {{1, 2, 3, 10}, {-1, -2, -3, 20}, {0.5f, 0, 0, 0}};
  const std::vector<float> t = {0.f, 0.05f, 0.1f};
  const msg::Header h{msg::Time{100, 5}, "camera_init"};
  const msg::PointCloud2 c = build_point_cloud2(h, pts, t);
  EXPECT_EQ(c.point_step, 20u);
  EXPECT_EQ(c.row_step, 60u);
  EXPECT_TRUE(c.is_dense);
  msg::PointCloud2 back;
  ASSERT_TRUE(decode_cdr(encode_cdr(c), back).ok());
  PointCloud2View v(back);
  ASSERT_TRUE(v.ok());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(v.x(i), pts[i].x);
    EXPECT_EQ(v.y(i), pts[i].y);
    EXPECT_EQ(v.z(i), pts[i].z);
    EXPECT_EQ(v.read(*v.intensity_field(), i), pts[i].intensity);
    EXPECT_EQ(*v.point_time_ns(v.time_field(), i, 0), std::llround(double(t[i]) * 1e9));
  }
  const msg::PointCloud2 no_time = build_point_cloud2(h, pts);
  EXPECT_EQ(no_time.point_step, 16u);
  EXPECT_EQ(PointCloud2View(no_time).time_field().base, PointTimeBase::kNone);
  EXPECT_THROW(build_point_cloud2(h, pts, std::vector<float>{1.f}), std::invalid_argument);
  const std::vector<XyziPoint> with_nan = {{std::numeric_limits<float>::quiet_NaN(), 0, 0, 0}};
  EXPECT_FALSE(build_point_cloud2(h, with_nan).is_dense);
}

}  // namespace
}  // namespace frlio::io::codec
