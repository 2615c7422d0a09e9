// Locale-free number parsing for the text file readers (std::from_chars).
#include "io/files/text_number.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

namespace frlio::io::detail {

std::optional<double> parse_double(std::string_view token) {
  if (token.empty()) return std::nullopt;
  if (token.front() == '+') token.remove_prefix(1);
  double value = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || ptr != token.data() + token.size()) return std::nullopt;
  return value;
}

std::optional<int64_t> parse_seconds_to_ns(std::string_view token) {
  if (token.empty()) return std::nullopt;
  if (token.find_first_of("eEnNiI") != std::string_view::npos) {
    const auto value = parse_double(token);
    if (!value || !std::isfinite(*value) || std::fabs(*value) > 9.2e9) return std::nullopt;
    return static_cast<int64_t>(std::llround(*value * 1e9));
  }
  bool negative = false;
  if (token.front() == '-' || token.front() == '+') {
    negative = token.front() == '-';
    token.remove_prefix(1);
  }
  const size_t dot = token.find('.');
  const std::string_view int_part = token.substr(0, dot);
  const std::string_view frac_part =
      dot == std::string_view::npos ? std::string_view{} : token.substr(dot + 1);
  if (int_part.empty() && frac_part.empty()) return std::nullopt;
  if (int_part.size() > 10) return std::nullopt;  // > 9.2e9 s does not fit int64 ns
  int64_t seconds = 0;
  for (char c : int_part) {
    if (c < '0' || c > '9') return std::nullopt;
    seconds = seconds * 10 + (c - '0');
  }
  int64_t nanos = 0;
  int digits = 0;
  bool round_up = false;
  for (char c : frac_part) {
    if (c < '0' || c > '9') return std::nullopt;
    if (digits < 9) {
      nanos = nanos * 10 + (c - '0');
    } else if (digits == 9) {
      round_up = c >= '5';
    }
    ++digits;
  }
  for (int i = digits; i < 9; ++i) nanos *= 10;
  if (round_up) ++nanos;
  constexpr int64_t kMaxSeconds = std::numeric_limits<int64_t>::max() / 1'000'000'000 - 1;
  if (seconds > kMaxSeconds) return std::nullopt;
  const int64_t total = seconds * 1'000'000'000 + nanos;
  return negative ? -total : total;
}

std::string_view format_ns_as_seconds(int64_t t_ns, char (&buffer)[32]) {
  const bool negative = t_ns < 0;
  // Work in unsigned to handle INT64_MIN.
  const uint64_t magnitude =
      negative ? static_cast<uint64_t>(-(t_ns + 1)) + 1 : static_cast<uint64_t>(t_ns);
  const int n = std::snprintf(buffer, sizeof(buffer), "%s%llu.%09llu", negative ? "-" : "",
                              static_cast<unsigned long long>(magnitude / 1'000'000'000ULL),
                              static_cast<unsigned long long>(magnitude % 1'000'000'000ULL));
  return std::string_view(buffer, n > 0 ? static_cast<size_t>(n) : 0);
}

int split_tokens(std::string_view line, std::string_view* tokens, int max_tokens) {
  int count = 0;
  size_t i = 0;
  const auto is_sep = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && is_sep(line[i])) ++i;
    if (i >= line.size()) break;
    size_t j = i;
    while (j < line.size() && !is_sep(line[j])) ++j;
    if (count < max_tokens) tokens[count] = line.substr(i, j - i);
    ++count;
    i = j;
  }
  return count;
}

}  // namespace frlio::io::detail
