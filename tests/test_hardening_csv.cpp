// SPDX-License-Identifier: MIT
// Hostile CSV logs and data for `identify` (issue 10, part A): the RFC 4180 reader, what is
// refused and what is skipped, scales near 1e297, a single speed, 10^6 rows, and a newline in
// the file name.
#include <gtest/gtest.h>

#include "support/process.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "frictionlab/core/error.hpp"
#include "frictionlab/identify/csv_log.hpp"
#include "frictionlab/identify/stribeck_fit.hpp"
#include "frictionlab/io/csv.hpp"

namespace fs = std::filesystem;
using namespace frictionlab;

namespace {

std::vector<std::vector<std::string>> parse(const std::string& text, CsvLimits limits = {}) {
  std::istringstream in(text);
  CsvReader r(in, limits);
  std::vector<std::vector<std::string>> out;
  std::vector<std::string> rec;
  while (r.next(rec)) out.push_back(rec);
  return out;
}

using Rows = std::vector<std::vector<std::string>>;

using test_support::scratch;

std::string refusal(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
  try {
    identify::read_csv_table(file, {"velocity", "force"});
  } catch (const InvalidParameter& e) {
    return e.what();
  }
  return "";
}

// Points on the Eq. 4 curve at the given speeds (both signs), with a small deterministic noise.
void curve(std::vector<double>& v, std::vector<double>& f, const std::vector<double>& speeds, double scale_v,
           double scale_f, int repeat = 5) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (double s : speeds)
    for (int sign : {1, -1})
      for (int k = 0; k < repeat; ++k) {
        const double x = sign * s;
        v.push_back(x * scale_v);
        f.push_back((sign * (1.0 + 0.5 * std::exp(-std::pow(s / 0.01, 2))) + 20.0 * x + noise(rng)) * scale_f);
      }
}

}  // namespace

TEST(HardeningCsv, Rfc4180Records) {
  EXPECT_EQ(parse("a,b\n1,2\n"), (Rows{{"a", "b"}, {"1", "2"}}));
  EXPECT_EQ(parse("a,b\r\n1,2\r\n"), (Rows{{"a", "b"}, {"1", "2"}}));                  // CRLF
  EXPECT_EQ(parse("a,b\r1,2\r3,4"), (Rows{{"a", "b"}, {"1", "2"}, {"3", "4"}}));      // old Mac CR, no final newline
  EXPECT_EQ(parse("\xEF\xBB\xBFvelocity,force\n1,2\n"), (Rows{{"velocity", "force"}, {"1", "2"}}));  // BOM
  EXPECT_EQ(parse("\"a,b\",\"say \"\"hi\"\"\",\"two\nlines\"\n"), (Rows{{"a,b", "say \"hi\"", "two\nlines"}}));
  EXPECT_EQ(parse("\"x\r\ny\",2\r\n3,4\r\n"), (Rows{{"x\r\ny", "2"}, {"3", "4"}}));
  EXPECT_EQ(parse(" 1 , 2\t,\n"), (Rows{{"1", "2", ""}}));                         // trimmed; trailing empty field
  EXPECT_EQ(parse("# a \"comment\", with a comma\n\n1,2\n"), (Rows{{"1", "2"}}));
  EXPECT_EQ(parse("\"\",\"\"\n"), (Rows{{"", ""}}));
  // Refused, with the line the problem starts on.
  for (const auto& [text, line, what] : std::vector<std::tuple<std::string, int, std::string>>{
           {"a,b\n1,\"open\n2,3\n", 2, "never closed"},
           {"a,b\n1,2\"x\n", 2, "a quote inside the unquoted field"},
           {"a,b\n\"x\"y,2\n", 2, "text after the closing quote"},
           {"\xEF\xBB" "a,b\n", 1, "byte order mark"}}) {
    try {
      parse(text);
      ADD_FAILURE() << "accepted: " << printable(text);
    } catch (const CsvError& e) {
      EXPECT_EQ(e.line, line) << printable(text);
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
  // Limits: a huge field or too many fields is refused without echoing the input.
  const std::string huge(1 << 20, '7');
  try {
    parse("a\n" + huge + "\n");
    ADD_FAILURE() << "a 1 MiB field accepted";
  } catch (const CsvError& e) {
    EXPECT_LT(std::string(e.what()).size(), 200u) << std::string(e.what()).substr(0, 300);
  }
  EXPECT_THROW(parse(std::string(10000, ',') + "\n"), CsvError);
  // Found by the fuzzer: doubled quotes skipped the field limit.
  std::string quotes = "\"";
  for (int i = 0; i < 300; ++i) quotes += "\"\"";
  CsvLimits small;
  small.max_field_bytes = 256;
  EXPECT_THROW(parse(quotes + "\"\n", small), CsvError);
}

TEST(HardeningCsv, PrintableEscapesAndTruncates) {
  EXPECT_EQ(printable("a\nb\rc\x01"), "a\\nb\\rc\\x01");
  EXPECT_EQ(printable(std::string(100, 'x'), 10), "xxxxxxxxxx... (100 bytes)");
}

TEST(HardeningCsv, LogsRefusedAndSkippedWithReasons) {
  const fs::path dir = scratch("logs");
  const fs::path f = dir / "log.csv";
  // Read right: quoted header names, a BOM, CRLF, comments and blank lines (counted).
  std::ofstream(f, std::ios::binary) << "\xEF\xBB\xBF# rig 3\r\n\"velocity\",\"force\"\r\n\r\n0.1,\"1.5\"\r\n# pause\r\n-0.2,-1\r\n";
  const auto t = identify::read_csv_table(f, {"velocity", "force"});
  EXPECT_EQ(t.columns[0], (std::vector<double>{0.1, -0.2}));
  EXPECT_EQ(t.lines, (std::vector<int>{4, 6}));
  EXPECT_EQ(t.skipped_text(), "skipped 2 comment lines, 1 empty line (not data)");
  // Old Mac line endings: a line number, and no echo of the whole file.
  std::string mac = "velocity,force\r";
  for (int i = 0; i < 5000; ++i) mac += "0.1,1\r";
  mac += "0.1,abc\r";
  std::string e = refusal(f, mac);
  EXPECT_NE(e.find("log.csv:5002: column 'force' is 'abc'"), std::string::npos) << e.substr(0, 300);
  EXPECT_LT(e.size(), 300u);
  // A quoted comma is one cell; an unquoted one is an extra cell, refused.
  e = refusal(f, "velocity,force\n0.1,\"1,5\"\n");
  EXPECT_NE(e.find("column 'force' is '1,5', not a finite number"), std::string::npos) << e;
  e = refusal(f, "velocity,force\n0.1,1,5\n");
  EXPECT_NE(e.find("log.csv:2: the row has 3 cells, the header 2"), std::string::npos) << e;
  e = refusal(f, "velocity,force,force\n0.1,1,2\n");
  EXPECT_NE(e.find("log.csv:1: columns 2 and 3 are both named 'force'"), std::string::npos) << e;
  e = refusal(f, "velocity,force [N],force [kN]\n0.1,1,2\n");
  EXPECT_NE(e.find("column 'force' is ambiguous"), std::string::npos) << e;
  e = refusal(f, "velocity,force\n0.1,\"" + std::string(100000, '9') + "\n");
  EXPECT_NE(e.find("log.csv:2:"), std::string::npos) << e.substr(0, 300);
  EXPECT_LT(e.size(), 300u);
  e = refusal(f, "velocity," + std::string(5000, 'F') + "\n0.1,1\n");
  EXPECT_LT(e.size(), 1500u) << e.substr(0, 300);
  fs::remove_all(dir);
}

// Values near 1e297 (or 1e-300) are fitted in scaled units: the same curve, scaled back.
TEST(HardeningCsv, ExtremeScalesFitOrFailWithAReason) {
  const std::vector<double> speeds{0.002, 0.005, 0.01, 0.02, 0.05, 0.1};
  std::vector<double> v1, f1, v2, f2, v3, f3;
  curve(v1, f1, speeds, 1.0, 1.0);
  curve(v2, f2, speeds, 1.0, 1e297);
  curve(v3, f3, speeds, 1e-300, 1.0);
  const auto a = identify::fit_stribeck(v1, f1, {});
  const auto b = identify::fit_stribeck(v2, f2, {});
  const auto c = identify::fit_stribeck(v3, f3, {});
  EXPECT_NEAR(a.set.beta1, 1.0, 0.02);
  EXPECT_NEAR(b.set.beta1 / 1e297, a.set.beta1, 1e-6 * a.set.beta1);
  EXPECT_NEAR(b.set.beta3 / 1e297, a.set.beta3, 1e-6 * a.set.beta3);
  EXPECT_NEAR(b.std_error[0] / 1e297, a.std_error[0], 1e-4 * a.std_error[0]);
  EXPECT_NEAR(c.set.beta3 * 1e-300, a.set.beta3, 1e-6 * a.set.beta3);
  EXPECT_EQ(a.stribeck_identifiable, b.stribeck_identifiable);
  // f ~ 1e297 at v ~ 1e-300: beta3 ~ 1e597 is not a double: a failure with the reason.
  std::vector<double> v4, f4;
  curve(v4, f4, speeds, 1e-300, 1e297);
  try {
    identify::fit_stribeck(v4, f4, {}, "huge.csv");
    ADD_FAILURE() << "a non-finite fit was returned";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("huge.csv: the fit is not finite"), std::string::npos) << e.what();
  }
}

// One speed in both directions: beta1 and beta3 cannot be separated.
TEST(HardeningCsv, SingleSpeedIsNotIdentifiable) {
  std::vector<double> v, f;
  curve(v, f, {0.05}, 1.0, 1.0, 10);
  try {
    identify::fit_stribeck(v, f, {}, "one.csv");
    ADD_FAILURE() << "a single speed was fitted";
  } catch (const identify::NotIdentifiable& e) {
    EXPECT_NE(std::string(e.what()).find("one.csv: not identifiable: all 20 points have the same speed"),
              std::string::npos) << e.what();
  }
  // Two speeds, but only one per direction with --directional.
  std::vector<double> v2, f2;
  curve(v2, f2, {0.05}, 1.0, 1.0, 10);
  curve(v2, f2, {0.1}, 1.0, 1.0, 10);
  EXPECT_NO_THROW(identify::fit_friction(v2, f2, {}));
  for (auto& x : v2)
    if (x < 0) x = -0.05;
  identify::FitOptions o;
  o.directional = true;
  EXPECT_THROW(identify::fit_friction(v2, f2, o), identify::NotIdentifiable);
}

// 10^6 points are binned (saying so) and fitted in seconds, with standard errors that do not
// depend on the bin size.
TEST(HardeningCsv, MillionPointsAreBinnedAndFast) {
  const std::size_t n = std::getenv("FRICTIONLAB_SANITIZED") ? 100000 : 1000000;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> speed(1e-4, 0.05);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<double> v(n), f(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = speed(rng), x = i % 2 ? s : -s;
    v[i] = x;
    f[i] = (x > 0 ? 1 : -1) * (1.0 + 0.5 * std::exp(-std::pow(s / 0.005, 2))) + 20.0 * x + noise(rng);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = identify::fit_stribeck(v, f, {});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(r.note.find("binned: " + std::to_string(n) + " points into"), std::string::npos) << r.note;
  EXPECT_LT(seconds, 30.0);  // about 1 s on an idle core; 5 minutes before binning
  ASSERT_TRUE(r.stribeck_identifiable) << r.note;
  EXPECT_NEAR(r.set.beta1, 1.0, 5 * r.std_error[0]);
  EXPECT_NEAR(r.set.beta3, 20.0, 5 * r.std_error[2]);
  // The standard errors do not depend on the bin size (bins of 200 or 500 points).
  identify::FitOptions coarser;
  coarser.max_points = static_cast<int>(n / 500);
  const auto c = identify::fit_stribeck(v, f, coarser);
  for (std::size_t j : {0u, 2u}) EXPECT_NEAR(c.std_error[j], r.std_error[j], 0.2 * r.std_error[j]) << j;
}
