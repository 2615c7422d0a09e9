// Writing report.json / report.md / plots, and the one-call evaluate_and_write (see report.hpp).
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "eval/report.hpp"

namespace frlio::eval {
namespace {

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot write");
}

}  // namespace

WrittenOutputs write_outputs(const EvalReport& report, const GroundTruth& gt,
                             const OutputOptions& options) {
  if (options.dir.empty()) throw std::invalid_argument("write_outputs: empty output directory");
  std::error_code ec;
  std::filesystem::create_directories(options.dir, ec);
  if (ec) throw std::runtime_error(options.dir + ": cannot create directory: " + ec.message());
  WrittenOutputs written;
  written.json_path = options.dir + "/report.json";
  written.markdown_path = options.dir + "/report.md";
  write_text(written.json_path, to_json(report));
  write_text(written.markdown_path, "# frlio eval\n\n" + to_markdown(report));
  if (options.plots) written.plots = write_plots(report, gt, options.dir, options.plot);
  return written;
}

EvalReport evaluate_and_write(const GroundTruth& gt, std::span<const Estimate> estimates,
                              const EvalConfig& config, const OutputOptions& output,
                              WrittenOutputs* written) {
  EvalReport report = evaluate(gt, estimates, config);
  WrittenOutputs w = write_outputs(report, gt, output);
  for (const auto& warning : w.plots.warnings) report.warnings.push_back(warning);
  if (!w.plots.warnings.empty()) {
    // Keep report.md/json consistent with the warnings just learned.
    std::ofstream(w.json_path, std::ios::trunc) << to_json(report);
    std::ofstream(w.markdown_path, std::ios::trunc) << "# frlio eval\n\n" << to_markdown(report);
  }
  if (written != nullptr) *written = std::move(w);
  return report;
}

}  // namespace frlio::eval
