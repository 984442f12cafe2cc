// CSV and JSON writers round-trip exactly (17 significant digits); malformed files are
// InputErrors naming the file, line and column.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "contacto/core/error.hpp"
#include "contacto/io/csv.hpp"
#include "contacto/io/json_file.hpp"
#include "io_test_paths.hpp"

namespace {

using contacto::InputError;
using contacto::NumericError;
using contacto::io::CsvTable;
using contacto::io::parseCsv;
using contacto::io::writeCsv;

CsvTable randomTable(int rows, int cols, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-300, 300);
  CsvTable t;
  for (int j = 0; j < cols; ++j) t.columns.push_back(j == 0 ? "t" : "c." + std::to_string(j) + ".fx");
  t.values.resize(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) t.values(i, j) = std::ldexp(u(gen), e(gen) / 3);
  t.values(0, 1) = std::numeric_limits<double>::denorm_min();
  t.values(0, 2) = std::numeric_limits<double>::max();
  t.values(1, 1) = -0.0;
  t.values(1, 2) = 0.1;  // not representable: must still round-trip bit for bit
  return t;
}

TEST(Csv, RoundTripIsBitExact) {
  const CsvTable t = randomTable(200, 7, 42);
  std::stringstream s;
  writeCsv(s, t);
  const CsvTable back = parseCsv(s, "mem.csv");
  ASSERT_EQ(back.columns, t.columns);
  ASSERT_EQ(back.values.rows(), t.values.rows());
  ASSERT_EQ(back.values.cols(), t.values.cols());
  for (Eigen::Index i = 0; i < t.values.rows(); ++i)
    for (Eigen::Index j = 0; j < t.values.cols(); ++j) ASSERT_EQ(back.values(i, j), t.values(i, j)) << i << "," << j;
  EXPECT_EQ(back.find("c.3.fx"), 3);
  EXPECT_EQ(back.find("nope"), -1);
  EXPECT_THROW(back.require("nope", "mem.csv"), InputError);
}

TEST(Csv, FewerDigitsLoseInformation) {
  // The reference for "17 digits are needed": 0.1 + 0.2 printed with 15 digits does not come back.
  CsvTable t;
  t.columns = {"x"};
  t.values.resize(1, 1);
  t.values(0, 0) = 0.1 + 0.2;
  std::stringstream s15, s17;
  writeCsv(s15, t, 15);
  writeCsv(s17, t);
  EXPECT_NE(parseCsv(s15, "a").values(0, 0), t.values(0, 0));
  EXPECT_EQ(parseCsv(s17, "b").values(0, 0), t.values(0, 0));
}

TEST(Csv, WriterRejectsNonFiniteAndSizeMismatch) {
  CsvTable t = randomTable(3, 3, 1);
  t.values(2, 1) = std::nan("");
  std::stringstream s;
  EXPECT_THROW(writeCsv(s, t), NumericError);
  CsvTable u = randomTable(3, 3, 1);
  u.columns.pop_back();
  EXPECT_THROW(writeCsv(s, u), NumericError);
}

std::string csvError(const std::string& text) {
  std::stringstream s(text);
  try {
    parseCsv(s, "f.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Csv, MalformedFilesNameLineAndColumn) {
  EXPECT_NE(csvError("").find("f.csv: empty CSV file"), std::string::npos);
  EXPECT_NE(csvError("t,x\n0,1\n1,abc\n").find("f.csv:3: column 'x': expected a finite number, got 'abc'"),
            std::string::npos)
      << csvError("t,x\n0,1\n1,abc\n");
  EXPECT_NE(csvError("t,x\n0,1,2\n").find("f.csv:2: expected 2 fields, got 3"), std::string::npos);
  EXPECT_NE(csvError("t,x,t\n").find("duplicate column name 't'"), std::string::npos);
  EXPECT_NE(csvError("t,,x\n").find("empty column name"), std::string::npos);
  EXPECT_NE(csvError("t,x\n0,inf\n").find("expected a finite number"), std::string::npos);
  EXPECT_NE(csvError("t,x\n0,1e999\n").find("expected a finite number"), std::string::npos);
  // Windows line ends and blank lines are accepted.
  std::stringstream ok("t,x\r\n0,1\r\n\r\n1,2\r\n");
  EXPECT_EQ(parseCsv(ok, "ok.csv").values.rows(), 2);
}

TEST(Json, RoundTripAndErrors) {
  contacto::testing::TempDir dir("json");
  nlohmann::json j;
  j["status"] = "solved";
  j["objective"] = 0.1 + 0.2;
  j["tiny"] = 4.9406564584124654e-324;
  j["list"] = {1.0 / 3.0, -2.5e-300, 7};
  contacto::io::writeJson(dir.path / "a.json", j);
  const nlohmann::json back = contacto::io::readJson(dir.path / "a.json");
  EXPECT_EQ(back, j);
  EXPECT_EQ(back["objective"].get<double>(), 0.1 + 0.2);
  EXPECT_EQ(contacto::io::requireNumber(back, "objective", "a.json"), 0.1 + 0.2);
  EXPECT_THROW(contacto::io::requireNumber(back, "status", "a.json"), InputError);
  EXPECT_THROW(contacto::io::requireField(back, "missing", "a.json"), InputError);

  nlohmann::json bad;
  bad["x"] = std::nan("");
  EXPECT_THROW(contacto::io::writeJson(dir.path / "b.json", bad), NumericError);
  EXPECT_FALSE(std::filesystem::exists(dir.path / "b.json"));

  std::ofstream(dir.path / "c.json") << "{\"a\": [1, 2,}";
  EXPECT_THROW(contacto::io::readJson(dir.path / "c.json"), InputError);
  EXPECT_THROW(contacto::io::readJson(dir.path / "none.json"), InputError);
}

}  // namespace
