#pragma once
// Numeric CSV tables (trajectory.csv, forces.csv, CSV motions): a header line of column names,
// then one row of numbers per sample, written with 17 significant digits so that a double
// round-trips exactly.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace contacto::io {

/// A header and a rows x columns matrix of numbers.
struct CsvTable {
  std::vector<std::string> columns;
  Eigen::MatrixXd values;  ///< one row per sample

  /// Index of a column, -1 if absent.
  Eigen::Index find(const std::string& name) const;
  /// Index of a column; InputError "<source>: missing column '<name>'" if absent.
  Eigen::Index require(const std::string& name, const std::string& source) const;
};

/// Writes header and rows ("%.*g" with `significant_digits`). NumericError on a non-finite value
/// or a header / matrix size mismatch.
void writeCsv(std::ostream& out, const CsvTable& table, int significant_digits = 17);

/// Parses a CSV table. InputError naming `source`, the line and the column for: an empty file,
/// an empty or duplicate column name, a row with the wrong number of fields, a field that is not a
/// finite number.
CsvTable parseCsv(std::istream& in, const std::string& source);
/// parseCsv on a file (InputError if it cannot be opened).
CsvTable readCsv(const std::filesystem::path& path);

}  // namespace contacto::io
