// WireWriter / WireReader implementation (see wire_stream.hpp).
#include "io/codec/wire_stream.hpp"

#include <limits>
#include <stdexcept>

namespace frlio::io::codec {

void WireWriter::align(std::size_t n) {
  if (!layout_.aligned || n <= 1) return;
  const std::size_t rel = out_.size() - layout_.origin;
  out_.insert(out_.end(), (n - rel % n) % n, uint8_t{0});
}

void WireWriter::write_string(std::string_view s) {
  write_count(s.size() + (layout_.nul_strings ? 1 : 0));
  out_.insert(out_.end(), s.begin(), s.end());
  if (layout_.nul_strings) out_.push_back(0);
}

void WireWriter::write_count(std::size_t n) {
  if (n > std::numeric_limits<uint32_t>::max()) {
    throw std::length_error("sequence/string longer than 2^32-1 elements");
  }
  write(static_cast<uint32_t>(n));
}

bool WireReader::fail(DecodeError error, std::string_view field, std::string problem) {
  if (result_.ok()) {
    result_.error = error;
    result_.offset = pos_;
    result_.field = std::string(field);
    result_.problem = std::move(problem);
  }
  return false;
}

bool WireReader::align(std::size_t n, std::string_view field) {
  if (!ok()) return false;
  if (!layout_.aligned || n <= 1) return true;
  // n is a power of two (2, 4, 8).
  const std::size_t pad = (n - ((pos_ - layout_.origin) & (n - 1))) & (n - 1);
  if (pad > remaining()) return fail(DecodeError::kTruncated, field, "padding runs past the end");
  pos_ += pad;
  return true;
}

bool WireReader::need_elements(std::size_t count, std::size_t element_bytes, DecodeError error,
                               std::string_view field) {
  if (!ok()) return false;
  // count <= remaining / element_bytes cannot overflow, unlike count * element_bytes.
  if (element_bytes == 0 || count > remaining() / element_bytes) {
    std::string problem =
        count == 1
            ? "need " + std::to_string(element_bytes) + " bytes"
            : std::to_string(count) + " elements of >= " + std::to_string(element_bytes) + " bytes";
    return fail(error, field, problem + ", " + std::to_string(remaining()) + " left");
  }
  return true;
}

bool WireReader::read(bool& v, std::string_view field) {
  uint8_t b = 0;
  if (!read(b, field)) return false;
  v = b != 0;  // any non-zero octet is true (implementations differ on validation)
  return true;
}

bool WireReader::read_string(std::string& s, std::string_view field) {
  uint32_t n = 0;
  if (!read(n, field)) return false;
  if (layout_.nul_strings && n == 0) {
    return fail(DecodeError::kBadString, field, "length 0 (CDR counts the NUL)");
  }
  if (!need_elements(n, 1, DecodeError::kLengthTooLarge, field)) return false;
  const auto* p = reinterpret_cast<const char*>(bytes_.data() + pos_);
  std::size_t len = n;
  if (layout_.nul_strings) {
    if (p[n - 1] != '\0') return fail(DecodeError::kBadString, field, "no terminating NUL");
    len = n - 1;
  }
  s.assign(p, len);
  pos_ += n;
  return true;
}

bool WireReader::read_count(uint32_t& n, std::size_t min_element_bytes, std::string_view field) {
  uint32_t count = 0;
  if (!read(count, field)) return false;
  const std::size_t min_bytes = min_element_bytes == 0 ? 1 : min_element_bytes;
  if (!need_elements(count, min_bytes, DecodeError::kLengthTooLarge, field)) return false;
  n = count;
  return true;
}

bool WireReader::finish(std::size_t max_trailing) {
  if (!ok()) return false;
  if (remaining() > max_trailing) {
    return fail(DecodeError::kTrailingBytes, "",
                std::to_string(remaining()) + " unread bytes after the last field");
  }
  return true;
}

WireLayout begin_cdr(std::vector<uint8_t>& out, Endian endian) {
  out.clear();
  out.push_back(0x00);
  out.push_back(endian == Endian::kLittle ? 0x01 : 0x00);
  out.push_back(0x00);
  out.push_back(0x00);
  return WireLayout{endian, true, true, kCdrHeaderSize};
}

WireReader open_cdr(std::span<const uint8_t> bytes) {
  if (bytes.size() < kCdrHeaderSize) {
    WireReader r(bytes, WireLayout{Endian::kLittle, true, true, 0});
    r.fail(DecodeError::kBadEncapsulation, "",
           "need 4 header bytes, have " + std::to_string(bytes.size()));
    return r;
  }
  if (bytes[0] != 0x00 || bytes[1] > 0x01) {
    WireReader r(bytes, WireLayout{Endian::kLittle, true, true, 0});
    r.fail(DecodeError::kBadEncapsulation, "",
           "representation id " + std::to_string(bytes[0]) + " " + std::to_string(bytes[1]) +
               " is not CDR_BE (00 00) or CDR_LE (00 01)");
    return r;
  }
  const Endian e = bytes[1] == 0x01 ? Endian::kLittle : Endian::kBig;
  return WireReader(bytes, WireLayout{e, true, true, kCdrHeaderSize});
}

}  // namespace frlio::io::codec
