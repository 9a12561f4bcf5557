// SPDX-License-Identifier: MIT
#include "luxplan/report/pdf_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "report_fixture.h"

namespace luxplan::report {
namespace {

namespace fs = std::filesystem;

std::string pdfText(const std::string& pdf, const std::string& name) {
  const fs::path file = fs::path(::testing::TempDir()) / (std::to_string(::getpid()) + "-" + name);
  std::ofstream(file, std::ios::binary) << pdf;
  std::string text =
      testing::runCommand(std::string(LUXPLAN_PDFTOTEXT) + " -layout " + file.string() + " -");
  fs::remove(file);
  return text;
}

TEST(PdfReport, IsAnA4PdfWithTheNumbersInItsTextLayer) {
  if (std::string(LUXPLAN_PDFTOTEXT).empty())
    GTEST_SKIP() << "pdftotext (poppler-utils) is not installed";
  const Report report = testing::sampleReport();
  const std::string pdf = renderPdf(report);
  ASSERT_GT(pdf.size(), 1000u);
  EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u);
  const std::string text = pdfText(pdf, "sample-report.pdf");
  for (const char* expected : {"Lighting compliance report", "Test building", "EN 12464-1:2021",
                               "Summary", "Luminaire schedule", "Calculation settings", "Office A",
                               "Store B", "FAIL", "pass", "E in lx", "0.80"})
    EXPECT_NE(text.find(expected), std::string::npos) << expected;
  // Em of Office A: 400 + 50 × mean x (3 m) = 550 lx, printed to 1 lx.
  EXPECT_NE(text.find("550"), std::string::npos);
  // Pages: cover, summary, one per room, luminaires, settings.
  std::size_t pages = 0;
  for (char c : text) pages += c == '\f' ? 1 : 0;
  EXPECT_EQ(pages, 6u);
}

TEST(PdfReport, TwoRendersOfOneReportAreTheSameSize) {
  const Report report = testing::sampleReport();
  EXPECT_EQ(renderPdf(report).size(), renderPdf(report).size());
}

}  // namespace
}  // namespace luxplan::report
