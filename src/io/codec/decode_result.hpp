// Outcome of decoding one serialized message (CDR or ROS 1): ok, or where and why it failed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

namespace frlio::io::codec {

/// Why a decode failed. Data conditions, never exceptions: corrupt input is expected in bags.
enum class DecodeError : uint8_t {
  kNone = 0,
  kBadEncapsulation,  ///< CDR header is not 00 00/00 01 + 2 option bytes (or fewer than 4 bytes)
  kTruncated,         ///< a field needs more bytes than remain
  kLengthTooLarge,    ///< a string/sequence length exceeds the bytes that remain (checked before
                      ///< allocating)
  kBadString,         ///< CDR string length 0 or missing its terminating NUL
  kInconsistent,      ///< decoded fine but fields disagree (CustomMsg point_num, PointCloud2 sizes)
  kTrailingBytes,     ///< more than 3 unread bytes after the last field (3 = allowed DDS padding)
  kUnsupportedType,   ///< the type name has no codec here
};

/// Short stable name of an error ("truncated", ...), for logs and counters.
const char* to_string(DecodeError error);

/// Result of a decode. On kInconsistent the output message is fully decoded (the caller may count
/// and still use it); on every other error the output holds a partial message and must be ignored.
struct DecodeResult {
  DecodeError error = DecodeError::kNone;
  std::size_t offset =
      0;                ///< byte offset in the input buffer (incl. the CDR header) of the problem
  std::string field;    ///< dotted field path, e.g. "header.frame_id" or "points"
  std::string problem;  ///< human-readable detail

  /// A kInconsistent result (offset 0: the problem is between fields, not at a byte).
  static DecodeResult inconsistent(std::string field, std::string problem) {
    return DecodeResult{DecodeError::kInconsistent, 0, std::move(field), std::move(problem)};
  }

  [[nodiscard]] bool ok() const { return error == DecodeError::kNone; }
  explicit operator bool() const { return ok(); }
  /// "truncated at byte 12 (header.frame_id): need 9 bytes, 3 left".
  [[nodiscard]] std::string message() const;
};

}  // namespace frlio::io::codec
