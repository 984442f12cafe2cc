// The figure script on a synthetic output directory: PNGs written; missing interpreter reported,
// not fatal; a broken input is a script failure, reported with its message.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "contacto/io/csv.hpp"
#include "contacto/io/figures.hpp"
#include "contacto/io/json_file.hpp"
#include "io_test_paths.hpp"

namespace {

namespace fs = std::filesystem;
using contacto::testing::TempDir;

void writeSynthetic(const fs::path& dir, int points) {
  nlohmann::json report;
  report["status"] = "solved";
  report["method"] = "continuous-min";
  nlohmann::json contact;
  contact["name"] = "RightFoot";
  contact["link"] = "RLEG_LINK5";
  contact["mu"] = 0.7;
  contact["points"] = nlohmann::json::array();
  for (int i = 0; i < points; ++i) contact["points"].push_back({0.1 * i, 0.0, -0.105});
  report["contacts"] = {contact};
  report["interval_list"] = {{0.0, 0.25}, {0.25, 0.5}};
  contacto::io::writeJson(dir / "report.json", report);
  contacto::io::CsvTable t;
  t.columns.push_back("t");
  for (int i = 0; i < points; ++i)
    for (const char* s : {"ft1", "ft2", "fn"}) t.columns.push_back("RightFoot." + std::to_string(i) + "." + s);
  t.values.resize(51, static_cast<Eigen::Index>(t.columns.size()));
  for (int k = 0; k <= 50; ++k) {
    t.values(k, 0) = 0.01 * k;
    for (int i = 0; i < points; ++i) {
      t.values(k, 1 + 3 * i) = std::sin(0.1 * k + i);
      t.values(k, 2 + 3 * i) = std::cos(0.1 * k);
      t.values(k, 3 + 3 * i) = 100.0 + i;
    }
  }
  std::ofstream out(dir / "surface_forces.csv");
  contacto::io::writeCsv(out, t);
}

bool isPng(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in && sig[1] == 'P' && sig[2] == 'N' && sig[3] == 'G';
}

TEST(Figures, SyntheticOutputGivesBothPngs) {
  if (!fs::exists(contacto::io::figurePython())) GTEST_SKIP() << "no " << contacto::io::figurePython();
  TempDir dir("fig");
  writeSynthetic(dir.path, 4);
  const auto r = contacto::io::makeFigures(contacto::testing::scriptsDir() / "plot_forces.py", dir.path);
  if (!r.made && r.note.find("matplotlib is not available") != std::string::npos) GTEST_SKIP() << r.note;
  ASSERT_TRUE(r.made) << r.note;
  EXPECT_EQ(r.files, (std::vector<std::string>{"cone_ratio.png", "contact_forces.png"}));
  EXPECT_TRUE(isPng(dir.path / "cone_ratio.png"));
  EXPECT_TRUE(isPng(dir.path / "contact_forces.png"));
  EXPECT_FALSE(fs::exists(dir.path / ".plot.log"));  // the capture is cleaned up
}

TEST(Figures, MissingColumnIsAReportedFailure) {
  if (!fs::exists(contacto::io::figurePython())) GTEST_SKIP();
  TempDir dir("figbad");
  writeSynthetic(dir.path, 4);
  // report.json says 5 points, the CSV has 4: the script must say which column is missing.
  auto report = contacto::io::readJson(dir.path / "report.json");
  report["contacts"][0]["points"].push_back({0.0, 0.0, 0.0});
  contacto::io::writeJson(dir.path / "report.json", report);
  const auto r = contacto::io::makeFigures(contacto::testing::scriptsDir() / "plot_forces.py", dir.path);
  EXPECT_FALSE(r.made);
  EXPECT_NE(r.note.find("RightFoot.4.ft1"), std::string::npos) << r.note;
}

TEST(Figures, MissingInterpreterIsANoteNotAnError) {
  TempDir dir("fignopy");
  writeSynthetic(dir.path, 3);
  ::setenv("CONTACTO_PYTHON", "/nonexistent/python3", 1);
  const auto r = contacto::io::makeFigures(contacto::testing::scriptsDir() / "plot_forces.py", dir.path);
  ::unsetenv("CONTACTO_PYTHON");
  EXPECT_FALSE(r.made);
  EXPECT_NE(r.note.find("/nonexistent/python3 not found"), std::string::npos) << r.note;
  EXPECT_FALSE(fs::exists(dir.path / "cone_ratio.png"));
}

TEST(Figures, PythonWithoutMatplotlibIsReported) {
  // An interpreter whose `import matplotlib` fails: a shell script standing in for python.
  TempDir dir("fignompl");
  writeSynthetic(dir.path, 3);
  const fs::path fake = dir.path / "fakepython";
  {
    std::ofstream f(fake);
    f << "#!/bin/sh\necho 'matplotlib is not available for fakepython' >&2\nexit 3\n";
  }
  fs::permissions(fake, fs::perms::owner_all);
  ::setenv("CONTACTO_PYTHON", fake.c_str(), 1);
  const auto r = contacto::io::makeFigures(contacto::testing::scriptsDir() / "plot_forces.py", dir.path);
  ::unsetenv("CONTACTO_PYTHON");
  EXPECT_FALSE(r.made);
  EXPECT_NE(r.note.find("matplotlib is not available"), std::string::npos) << r.note;
}

}  // namespace
