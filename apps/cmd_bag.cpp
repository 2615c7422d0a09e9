// `frlio bag info` and `frlio bag convert`: inspect and convert rosbag2 (sqlite3, MCAP) and
// ROS 1 bags without ROS installed.
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.hpp"
#include "io/bag/bag_reader.hpp"
#include "io/rosbag2/bag_convert.hpp"
#include "io/rosbag2/merge_reader.hpp"

namespace frlio::apps {
namespace {

namespace fs = std::filesystem;
using io::BagError;

const char* format_name(io::BagFormat f) {
  switch (f) {
    case io::BagFormat::kSqlite3:
      return "sqlite3";
    case io::BagFormat::kMcap:
      return "mcap";
    case io::BagFormat::kRos1:
      return "ros1";
  }
  return "?";
}

/// "2013-10-11T18:51:33.016203289Z (1381517493016203289 ns)".
std::string format_time(int64_t t_ns) {
  const int64_t sec = t_ns >= 0 ? t_ns / 1'000'000'000 : (t_ns - 999'999'999) / 1'000'000'000;
  const int64_t nsec = t_ns - sec * 1'000'000'000;
  const std::time_t tt = static_cast<std::time_t>(sec);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%09lldZ (%lld ns)",
                tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<long long>(nsec), static_cast<long long>(t_ns));
  return buf;
}

std::string human_bytes(uintmax_t bytes) {
  char buf[32];
  if (bytes >= (1u << 20)) {
    std::snprintf(buf, sizeof buf, "%.1f MiB", double(bytes) / (1 << 20));
  } else if (bytes >= 1024) {
    std::snprintf(buf, sizeof buf, "%.1f KiB", double(bytes) / 1024);
  } else {
    std::snprintf(buf, sizeof buf, "%ju B", bytes);
  }
  return buf;
}

void print_issues(const std::vector<io::BagIssue>& issues) {
  std::printf("Issues:            %zu\n", issues.size());
  for (const io::BagIssue& i : issues) {
    std::printf("  - %s", i.file.c_str());
    if (i.offset) std::printf(" @%llu", static_cast<unsigned long long>(i.offset));
    if (!i.topic.empty()) std::printf(" [%s]", i.topic.c_str());
    std::printf(": %s\n", i.problem.c_str());
  }
}

int run_info(const std::string& path) {
  std::unique_ptr<io::BagReader> reader = io::open_bag(path);
  std::vector<std::string> files{path};
  if (const auto* merged = dynamic_cast<const io::rosbag2::MergeReader*>(reader.get())) {
    files = merged->files();
  }
  uintmax_t total_bytes = 0;
  for (const std::string& f : files) {
    std::error_code ec;
    const uintmax_t size = fs::file_size(f, ec);
    if (!ec) total_bytes += size;
  }
  uint64_t count = 0;
  for (const io::TopicInfo& t : reader->topics()) count += t.message_count;
  const int64_t duration_ns = reader->end_time_ns() - reader->start_time_ns();
  std::printf("Files:             %s\n", files.front().c_str());
  for (size_t i = 1; i < files.size(); ++i)
    std::printf("                   %s\n", files[i].c_str());
  std::printf("Bag size:          %s\n", human_bytes(total_bytes).c_str());
  std::printf("Storage id:        %s\n", format_name(reader->format()));
  std::printf("Duration:          %.9fs\n", duration_ns * 1e-9);
  std::printf("Start:             %s\n", format_time(reader->start_time_ns()).c_str());
  std::printf("End:               %s\n", format_time(reader->end_time_ns()).c_str());
  std::printf("Messages:          %llu\n", static_cast<unsigned long long>(count));
  std::printf("Topic information:%s\n", reader->topics().empty() ? " (none)" : "");
  for (const io::TopicInfo& t : reader->topics()) {
    // Mean rate over the bag's duration (as `ros2 bag info` users compute it).
    const double rate = duration_ns > 0 ? double(t.message_count) / (duration_ns * 1e-9) : 0.0;
    std::printf("  Topic: %s | Type: %s | Count: %llu | Serialization Format: %s | Rate: %.2f Hz\n",
                t.name.c_str(), t.type.c_str(), static_cast<unsigned long long>(t.message_count),
                t.serialization_format.c_str(), rate);
  }
  print_issues(reader->issues());
  return 0;
}

struct ConvertArgs {
  std::string in;
  std::string out;
  std::vector<std::string> topics;
  std::string format = "mcap";
  std::string compression = "zstd";
  std::string distro = "jazzy";
};

int run_convert(const ConvertArgs& a) {
  io::rosbag2::ConvertOptions options;
  options.topics = a.topics;
  options.write.format = a.format == "sqlite3" ? io::BagFormat::kSqlite3 : io::BagFormat::kMcap;
  options.write.compression = a.compression == "zstd"  ? io::BagCompression::kZstd
                              : a.compression == "lz4" ? io::BagCompression::kLz4
                                                       : io::BagCompression::kNone;
  options.write.distro = a.distro == "humble" ? io::RosDistro::kHumble : io::RosDistro::kJazzy;
  const io::rosbag2::ConvertReport report = io::rosbag2::convert_bag(a.in, a.out, options);
  for (const std::string& t : report.missing_topics) {
    std::fprintf(stderr, "frlio bag convert: warning: topic %s is not in %s\n", t.c_str(),
                 a.in.c_str());
  }
  uint64_t skipped = 0;
  for (const auto& [topic, n] : report.skipped_unsupported) {
    std::fprintf(stderr,
                 "frlio bag convert: warning: skipped %llu message(s) of %s: no ROS 1 -> CDR "
                 "transcoder for this type\n",
                 static_cast<unsigned long long>(n), topic.c_str());
    skipped += n;
  }
  uint64_t failed = 0;
  for (const auto& [topic, n] : report.transcode_failures) {
    std::fprintf(stderr, "frlio bag convert: warning: %llu message(s) of %s failed to decode\n",
                 static_cast<unsigned long long>(n), topic.c_str());
    failed += n;
  }
  for (const std::string& w : report.warnings) std::fprintf(stderr, "  %s\n", w.c_str());
  for (const io::BagIssue& i : report.input_issues) {
    std::fprintf(stderr, "frlio bag convert: input issue: %s: %s\n", i.file.c_str(),
                 i.problem.c_str());
  }
  std::printf(
      "wrote %s (%s%s%s, %s): %llu of %llu messages; skipped %llu unsupported, %llu "
      "undecodable, %llu kept despite inconsistencies\n",
      a.out.c_str(), a.format.c_str(), a.format == "mcap" ? ", " : "",
      a.format == "mcap" ? a.compression.c_str() : "", a.distro.c_str(),
      static_cast<unsigned long long>(report.messages_written),
      static_cast<unsigned long long>(report.messages_read),
      static_cast<unsigned long long>(skipped), static_cast<unsigned long long>(failed),
      static_cast<unsigned long long>(report.inconsistent_kept));
  return 0;
}

/// Runs `fn`, turning BagError (data problems at the edge) into a message and exit code 1.
template <typename Fn>
int guarded(const char* what, Fn&& fn) {
  try {
    return fn();
  } catch (const BagError& e) {
    std::fprintf(stderr, "frlio bag %s: error: %s\n", what, e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "frlio bag %s: error: %s\n", what, e.what());
  }
  return 1;
}

}  // namespace

void add_bag_commands(CLI::App& app, CommandStatus& status) {
  CLI::App* bag =
      app.add_subcommand("bag", "Inspect and convert bags (rosbag2 sqlite3/MCAP, ROS 1)");
  bag->require_subcommand(1);

  auto path = std::make_shared<std::string>();
  CLI::App* info = bag->add_subcommand(
      "info", "Summarise a bag: files, storage, duration, start/end, topics with counts and rates");
  info->add_option("path", *path, "bag directory, .db3, .mcap or ROS 1 .bag")->required();
  info->callback(
      [path, &status] { status.exit_code = guarded("info", [&] { return run_info(*path); }); });

  auto args = std::make_shared<ConvertArgs>();
  CLI::App* convert = bag->add_subcommand(
      "convert",
      "Convert a bag to a rosbag2 directory (ROS 1 input: supported types transcoded to CDR)");
  convert->add_option("in", args->in, "input bag (any format)")->required();
  convert->add_option("out", args->out, "output bag directory (must not exist or be empty)")
      ->required();
  convert->add_option("--topics", args->topics, "topics to copy (default: all)");
  convert->add_option("--format", args->format, "output storage")
      ->check(CLI::IsMember({"mcap", "sqlite3"}))
      ->capture_default_str();
  convert->add_option("--compression", args->compression, "MCAP chunk compression")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}))
      ->capture_default_str();
  convert->add_option("--distro", args->distro, "target ROS 2 distribution (schema/metadata)")
      ->check(CLI::IsMember({"humble", "jazzy"}))
      ->capture_default_str();
  convert->callback([args, &status] {
    status.exit_code = guarded("convert", [&] { return run_convert(*args); });
  });
}

}  // namespace frlio::apps
