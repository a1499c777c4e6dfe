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
    std::vector<std::string> extra; // columns outside `required` and `optional` (ExtraColumns::keep), header order
    std::vector<std::vector<std::string>> rows;
    std::vector<std::size_t> line_of_row; // file line of each data row
    std::size_t header_line = 0;

    // Index of a column, or -1.
    int column(const std::string &name) const;
    // A finite number from row r, column c; throws CsvError naming file, line and column.
    double number(std::size_t r, int c) const;
    std::string where(std::size_t r, int c) const;
};

// What a column outside `required` and `optional` is: an error (input a run
// builds from, where a misspelt column would be silently ignored physics), or
// kept and listed in CsvTable::extra (catalogues that carry more than aedem reads).
enum class ExtraColumns { refuse, keep };

// Reads a CSV file with a header row naming its columns.
CsvTable read_csv(const std::string &path, const std::vector<std::string> &required,
                  const std::vector<std::string> &optional, ExtraColumns extra = ExtraColumns::refuse);

} // namespace aedem
