// CDR encode/decode instantiations for every supported message (see cdr.hpp).
#include "io/codec/cdr.hpp"

#include "io/codec/wire_visitors.hpp"

namespace frlio::io::codec {

template <CodecMessage T>
void encode_cdr(const T& m, std::vector<uint8_t>& out, Endian endian) {
  WireWriter w(out, begin_cdr(out, endian));
  detail::EncodeVisitor<detail::Dialect::kCdr> v(w, 0);
  v.encode(m);
}

template <CodecMessage T>
DecodeResult decode_cdr(std::span<const uint8_t> bytes, T& out) {
  WireReader r = open_cdr(bytes);
  if (!r.ok()) return r.result();
  detail::DecodeVisitor<detail::Dialect::kCdr> v(r);
  v.decode(out);
  if (r.finish(3)) return check_consistency(out);
  DecodeResult result = r.result();
  if (!v.failed_path().empty()) result.field = v.failed_path();
  return result;
}

template <CodecMessage T>
DecodeResult check_consistency(const T& m) {
  if constexpr (std::is_same_v<T, msg::CustomMsg>) {
    if (m.point_num != m.points.size()) {
      return DecodeResult::inconsistent("point_num", "point_num " + std::to_string(m.point_num) +
                                                         " but " + std::to_string(m.points.size()) +
                                                         " points");
    }
  } else if constexpr (std::is_same_v<T, msg::PointCloud2>) {
    const uint64_t min_row = uint64_t{m.width} * m.point_step;
    if (m.row_step < min_row) {
      return DecodeResult::inconsistent("row_step", "row_step " + std::to_string(m.row_step) +
                                                        " < width " + std::to_string(m.width) +
                                                        " * point_step " +
                                                        std::to_string(m.point_step));
    }
    const uint64_t expected = uint64_t{m.row_step} * m.height;
    if (m.data.size() != expected) {
      return DecodeResult::inconsistent(
          "data", "data has " + std::to_string(m.data.size()) +
                      " bytes, row_step * height = " + std::to_string(expected));
    }
  }
  return DecodeResult{};
}

#define FRLIO_INSTANTIATE(Type, name)                                                   \
  template void encode_cdr<msg::Type>(const msg::Type&, std::vector<uint8_t>&, Endian); \
  template DecodeResult decode_cdr<msg::Type>(std::span<const uint8_t>, msg::Type&);    \
  template DecodeResult check_consistency<msg::Type>(const msg::Type&);                 \
  template <>                                                                           \
  const char* ros2_type_name<msg::Type>() {                                             \
    return name;                                                                        \
  }
FRLIO_CODEC_FOR_EACH_MESSAGE(FRLIO_INSTANTIATE)
#undef FRLIO_INSTANTIATE

}  // namespace frlio::io::codec
