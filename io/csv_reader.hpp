#pragma once
// Minimal CSV tables with a header row. Errors name the file, the row (1-based
// line number in the file) and the column.
#include <stdexcept>
#include <string>
#include <vector>

namespace aedem {

struct CsvError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct CsvTable {
    std::string path;
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    std::vector<std::size_t> line_of_row; // file line of each data row

    // Index of a column, or -1.
    int column(const std::string &name) const;
    // A finite number from row r, column c; throws CsvError naming file, line and column.
    double number(std::size_t r, int c) const;
    std::string where(std::size_t r, int c) const;
};

// Reads a CSV file; `allowed` lists the column names accepted (others are an error).
CsvTable read_csv(const std::string &path, const std::vector<std::string> &required,
                  const std::vector<std::string> &optional);

} // namespace aedem
