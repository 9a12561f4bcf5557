// SPDX-License-Identifier: MIT
#include "report_outputs.h"

#include <chrono>
#include <filesystem>

#include "luxplan/core/error.h"
#include "luxplan/report/exports.h"
#include "luxplan/report/pdf_report.h"

namespace luxplan::cli {

void addReportOptions(CLI::App* command, ReportRequest& request) {
  command->add_option(
      "--report", request.pdf,
      "Write the compliance report as PDF (cover, summary, a plan per room, luminaires, settings)");
  command->add_option("--report-csv", request.csv,
                      "Write the compliance report as CSV, one row per room");
  command->add_option(
      "--report-json", request.json,
      "Write the compliance report as JSON (rooms with the keys of --json, the requirement used, "
      "grid points)");
  command->add_option("--report-points", request.points,
                      "Write every work-plane grid point as CSV: room, iu, iv, x, y, z, E_lx");
}

void checkWritable(const std::string& target) {
  if (target.empty()) return;
  const std::filesystem::path parent = std::filesystem::path(target).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw Error(target, "cannot write: directory " + parent.string() + " does not exist");
}

void checkReportTargets(const ReportRequest& request) {
  for (const std::string* target : {&request.pdf, &request.csv, &request.json, &request.points})
    checkWritable(*target);
}

double stageReports(io::AtomicOutputs& outputs, const ReportRequest& request,
                    const report::Report& report) {
  double pdfSeconds = 0;
  if (!request.pdf.empty()) {
    const auto start = std::chrono::steady_clock::now();
    outputs.stage(request.pdf, report::renderPdf(report));
    pdfSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  if (!request.csv.empty()) outputs.stage(request.csv, report::roomsCsv(report));
  if (!request.json.empty()) outputs.stage(request.json, report::reportJson(report).dump(2) + "\n");
  if (!request.points.empty()) outputs.stage(request.points, report::pointsCsv(report));
  return pdfSeconds;
}

}  // namespace luxplan::cli
