// DecodeResult text helpers.
#include "io/codec/decode_result.hpp"

namespace frlio::io::codec {

const char* to_string(DecodeError error) {
  switch (error) {
    case DecodeError::kNone:
      return "ok";
    case DecodeError::kBadEncapsulation:
      return "bad encapsulation header";
    case DecodeError::kTruncated:
      return "truncated";
    case DecodeError::kLengthTooLarge:
      return "length exceeds remaining bytes";
    case DecodeError::kBadString:
      return "malformed string";
    case DecodeError::kInconsistent:
      return "inconsistent fields";
    case DecodeError::kTrailingBytes:
      return "trailing bytes";
    case DecodeError::kUnsupportedType:
      return "unsupported type";
  }
  return "unknown error";
}

std::string DecodeResult::message() const {
  if (ok()) return "ok";
  std::string s = to_string(error);
  s += " at byte " + std::to_string(offset);
  if (!field.empty()) s += " (" + field + ")";
  if (!problem.empty()) s += ": " + problem;
  return s;
}

}  // namespace frlio::io::codec
