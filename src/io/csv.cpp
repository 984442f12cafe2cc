#include "contacto/io/csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <istream>
#include <ostream>
#include <set>
#include <sstream>

#include "contacto/core/error.hpp"
#include "contacto/core/input_file.hpp"

namespace contacto::io {

Eigen::Index CsvTable::find(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<Eigen::Index>(i);
  return -1;
}

Eigen::Index CsvTable::require(const std::string& name, const std::string& source) const {
  const Eigen::Index i = find(name);
  if (i < 0) throw InputError(source + ": missing column '" + name + "'");
  return i;
}

void writeCsv(std::ostream& out, const CsvTable& table, int significant_digits) {
  if (static_cast<Eigen::Index>(table.columns.size()) != table.values.cols())
    throw NumericError("writeCsv: " + std::to_string(table.columns.size()) + " column names for " +
                       std::to_string(table.values.cols()) + " columns");
  for (std::size_t j = 0; j < table.columns.size(); ++j) out << (j ? "," : "") << table.columns[j];
  out << '\n';
  char buffer[64];
  std::string line;
  for (Eigen::Index i = 0; i < table.values.rows(); ++i) {
    line.clear();
    for (Eigen::Index j = 0; j < table.values.cols(); ++j) {
      const double v = table.values(i, j);
      if (!std::isfinite(v))
        throw NumericError("writeCsv: non-finite value in row " + std::to_string(i) + ", column '" +
                           table.columns[static_cast<std::size_t>(j)] + "'");
      const int n = std::snprintf(buffer, sizeof buffer, "%.*g", significant_digits, v);
      if (j) line += ',';
      line.append(buffer, static_cast<std::size_t>(n));
    }
    line += '\n';
    out << line;
  }
}

namespace {
std::vector<std::string> splitLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string::size_type start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  for (auto& f : fields) {  // trim blanks (and a CR of Windows line ends)
    const auto a = f.find_first_not_of(" \t\r");
    const auto b = f.find_last_not_of(" \t\r");
    f = a == std::string::npos ? std::string() : f.substr(a, b - a + 1);
  }
  return fields;
}
}  // namespace

CsvTable parseCsv(std::istream& in, const std::string& source) {
  CsvTable table;
  std::string line;
  int line_number = 0;
  bool have_header = false;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank lines
    const auto fields = splitLine(line);
    const std::string where = source + ":" + std::to_string(line_number);
    if (!have_header) {
      std::set<std::string> seen;
      for (std::size_t j = 0; j < fields.size(); ++j) {
        if (fields[j].empty()) throw InputError(where + ": column " + std::to_string(j + 1) + ": empty column name");
        if (!seen.insert(fields[j]).second)
          throw InputError(where + ": column " + std::to_string(j + 1) + ": duplicate column name '" + fields[j] + "'");
      }
      table.columns = fields;
      have_header = true;
      continue;
    }
    if (fields.size() != table.columns.size())
      throw InputError(where + ": expected " + std::to_string(table.columns.size()) + " fields, got " +
                       std::to_string(fields.size()));
    std::vector<double> row(fields.size());
    for (std::size_t j = 0; j < fields.size(); ++j) {
      const char* s = fields[j].c_str();
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(s, &end);
      if (fields[j].empty() || end != s + fields[j].size() || !std::isfinite(v))
        throw InputError(where + ": column '" + table.columns[j] + "': expected a finite number, got '" + fields[j] +
                         "'");
      row[j] = v;
    }
    rows.push_back(std::move(row));
  }
  if (!have_header) throw InputError(source + ": empty CSV file (expected a header line)");
  table.values.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(table.columns.size()));
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < rows[i].size(); ++j)
      table.values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
  return table;
}

CsvTable readCsv(const std::filesystem::path& path) {
  std::istringstream in(withoutUtf8Bom(readInputFile(path.string(), "CSV file", kMaxCsvBytes)));
  return parseCsv(in, path.string());
}

}  // namespace contacto::io
