// A plain-text table with aligned columns, for the CLI's human report.
#ifndef CDR_CLIENTS_CLI_TABLE_H_
#define CDR_CLIENTS_CLI_TABLE_H_

#include <string>
#include <vector>

namespace cdr::cli {

class TextTable {
 public:
  enum class Align { kLeft, kRight };

  // Adds a column; cells of this column are padded to its widest cell
  // (widths in UTF-8 code points: "°" is one).
  void AddColumn(std::string header, Align align);
  // Adds a row; missing cells are blank, extra cells are dropped.
  void AddRow(std::vector<std::string> cells);
  // The table, each line prefixed by `indent` and ended by '\n': the header
  // row, a rule of dashes, then the rows.
  std::string Render(const std::string& indent) const;

 private:
  std::vector<std::string> headers_;
  std::vector<Align> aligns_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace cdr::cli

#endif  // CDR_CLIENTS_CLI_TABLE_H_
