#include "io/csv_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace aedem {

namespace {

std::string trim(const std::string &s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos)
        return "";
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string &line) {
    std::vector<std::string> out;
    std::string cell;
    for (char c : line) {
        if (c == ',') {
            out.push_back(trim(cell));
            cell.clear();
        } else
            cell += c;
    }
    out.push_back(trim(cell));
    return out;
}

} // namespace

int CsvTable::column(const std::string &name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == name)
            return static_cast<int>(i);
    return -1;
}

std::string CsvTable::where(std::size_t r, int c) const {
    return fmt::format("{}:{}: column '{}'", path, line_of_row[r], header[static_cast<std::size_t>(c)]);
}

double CsvTable::number(std::size_t r, int c) const {
    const std::string &cell = rows[r][static_cast<std::size_t>(c)];
    if (cell.empty())
        throw CsvError(fmt::format("{}: empty value", where(r, c)));
    char *end = nullptr;
    errno = 0;
    const double v = std::strtod(cell.c_str(), &end);
    if (end != cell.c_str() + cell.size() || errno == ERANGE)
        throw CsvError(fmt::format("{}: '{}' is not a number", where(r, c), cell));
    if (!std::isfinite(v))
        throw CsvError(fmt::format("{}: '{}' is not a finite number", where(r, c), cell));
    return v;
}

CsvTable read_csv(const std::string &path, const std::vector<std::string> &required,
                  const std::vector<std::string> &optional, ExtraColumns extra) {
    // the error_code overload: the throwing one would escape as filesystem_error (a path too long, say)
    std::error_code ec;
    const std::filesystem::file_status st = std::filesystem::status(path, ec);
    if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
        throw CsvError(fmt::format("{}: cannot open the CSV file: not a regular file", path));
    std::ifstream in(path);
    if (!in)
        throw CsvError(fmt::format("{}: cannot open the CSV file", path));
    CsvTable t;
    t.path = path;
    std::string line;
    std::size_t line_no = 0;
    bool have_header = false;
    while (std::getline(in, line)) {
        ++line_no;
        // a UTF-8 byte order mark (spreadsheet exports) is not part of the first column's name
        if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0)
            line.erase(0, 3);
        const std::string s = trim(line);
        if (s.empty() || s[0] == '#')
            continue;
        if (!have_header) {
            t.header = split(s);
            t.header_line = line_no;
            for (std::size_t c = 0; c < t.header.size(); ++c) {
                const std::string &h = t.header[c];
                const bool known =
                    std::count(required.begin(), required.end(), h) || std::count(optional.begin(), optional.end(), h);
                if (!known && extra == ExtraColumns::refuse)
                    throw CsvError(fmt::format("{}:{}: unknown column '{}'", path, line_no, h));
                if (h.empty())
                    throw CsvError(fmt::format("{}:{}: column {} has no name", path, line_no, c + 1));
                if (!known)
                    t.extra.push_back(h);
                if (std::count(t.header.begin(), t.header.end(), h) > 1)
                    throw CsvError(fmt::format("{}:{}: duplicate column '{}'", path, line_no, h));
            }
            for (const std::string &r : required)
                if (t.column(r) < 0)
                    throw CsvError(fmt::format("{}:{}: missing column '{}'", path, line_no, r));
            have_header = true;
            continue;
        }
        std::vector<std::string> cells = split(s);
        if (cells.size() != t.header.size())
            throw CsvError(fmt::format("{}:{}: {} values, the header has {} columns", path, line_no, cells.size(),
                                       t.header.size()));
        t.rows.push_back(std::move(cells));
        t.line_of_row.push_back(line_no);
    }
    if (!have_header)
        throw CsvError(fmt::format("{}: no header row", path));
    if (t.rows.empty())
        throw CsvError(fmt::format("{}: no data rows", path));
    return t;
}

} // namespace aedem
