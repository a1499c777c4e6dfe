// The rebuild a resumed run starts with: a column whose chunk checksum was
// broken after the checkpoint (the rows past the mark half-rewritten, as a
// kill inside the rewrite leaves it) is cut back to intact rows, while damage
// to the rows the checkpoint vouches for is refused and leaves the file as it
// was.
#include "io/h5_rebuild.hpp"
#include "io/h5_writer.hpp"
#include "io/row_digest.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

using namespace aedem;

namespace {

constexpr std::size_t kept_rows = 1500, written_rows = 3000; // chunks of 1024 rows: the mark is inside chunk 1
constexpr std::size_t grid_kept = 5, grid_written = 9;       // a [rows][4][3] column

double value(std::size_t k) {
    return 0.25 * static_cast<double>(k) - 7.0 / (1.0 + static_cast<double>(k));
}
std::uint32_t cell(std::size_t row, std::size_t e) {
    return static_cast<std::uint32_t>(1000 * row + 7 * e + 3);
}

std::string temp_path(const char *name) {
    return (std::filesystem::temp_directory_path() / (std::string("aedem_rebuild_") + name + ".h5")).string();
}

// Writes the file, returning the marks a checkpoint taken after kept_rows
// (and grid_kept) rows would hold.
ColumnMarks write_file(const std::string &path) {
    ColumnMarks marks;
    H5File f(path);
    f.write_text("/parameters/case_text", "[loading]\nfinal_strain = 0.01\n");
    f.write_array("/bonds/id", std::vector<std::uint32_t>{4, 8, 15}, "1");
    f.set_attribute("/bonds/id", "meaning", "row = bond id");
    H5Column<double> series(f, "/observables/stress/value", "Pa");
    H5Column<std::uint32_t> grid(f, "/particles/grid/value", "1", {4, 3});
    for (std::size_t k = 0; k < written_rows; ++k) {
        series.append(value(k));
        if (k + 1 == kept_rows)
            marks["/observables/stress/value"] = ColumnMark{series.size(), series.digest(), true};
    }
    for (std::size_t r = 0; r < grid_written; ++r) {
        std::vector<std::uint32_t> row(12);
        for (std::size_t e = 0; e < 12; ++e)
            row[e] = cell(r, e);
        grid.append(row.data(), 1);
        if (r + 1 == grid_kept)
            marks["/particles/grid/value"] = ColumnMark{grid.size(), grid.digest(), true};
    }
    f.set_attribute("/", "status", "running");
    f.flush();
    return marks;
}

// Overwrites 8 bytes of the stored chunk holding `row` of the 1-D column.
void damage_row(const std::string &path, std::size_t row) {
    haddr_t address = 0;
    {
        const H5File f = H5File::open_read_only(path);
        const hid_t set = H5Dopen2(f.id(), "/observables/stress/value", H5P_DEFAULT);
        REQUIRE(set >= 0);
        const hsize_t offset[1] = {row / 1024 * 1024};
        unsigned mask = 0;
        hsize_t size = 0;
        REQUIRE(H5Dget_chunk_info_by_coord(set, offset, &mask, &address, &size) >= 0);
        H5Dclose(set);
    }
    std::FILE *file = std::fopen(path.c_str(), "r+b");
    REQUIRE(file);
    std::fseek(file, static_cast<long>(address + 8 * (row % 1024)), SEEK_SET);
    const double garbage = -1.0e300;
    std::fwrite(&garbage, sizeof garbage, 1, file);
    std::fclose(file);
}

std::string bytes_of(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

} // namespace

TEST_CASE("a row digest does not depend on how rows were grouped into appends, and sees one changed row") {
    std::vector<double> rows(24);
    for (std::size_t k = 0; k < rows.size(); ++k)
        rows[k] = value(k);
    const std::size_t row_bytes = 3 * sizeof(double); // rows of 3 values
    const std::uint64_t whole = digest_rows(0, rows.data(), 8, row_bytes);
    std::uint64_t parts = digest_rows(0, rows.data(), 3, row_bytes);
    parts = digest_rows(parts, rows.data() + 9, 5, row_bytes);
    CHECK(whole == parts);
    rows[13] = std::nextafter(rows[13], 1e9);
    CHECK(digest_rows(0, rows.data(), 8, row_bytes) != whole);
    // rows of 5 bytes: the tail of each row counts too
    std::vector<unsigned char> small{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
    const std::uint64_t a = digest_rows(0, small.data(), 2, 5);
    small[9] = 11;
    CHECK(digest_rows(0, small.data(), 2, 5) != a);
}

TEST_CASE("a column whose checksum broke past the checkpoint is rebuilt from its intact rows") {
    const std::string path = temp_path("past");
    const ColumnMarks marks = write_file(path);
    damage_row(path, 1800); // chunk 1 (rows 1024..2047) now fails its checksum; rows up to 1499 are intact
    {
        // cutting the column back in place has to rewrite the damaged chunk: this is how a resume used to fail
        H5File f = H5File::open_existing(path);
        CHECK_THROWS_AS(H5Column<double>::reopen(f, "/observables/stress/value", kept_rows, 0), H5Error);
    }
    rebuild_cut_back(path, marks);
    CHECK_FALSE(std::filesystem::exists(path + ".rebuilding"));
    const H5File f = H5File::open_read_only(path);
    const std::vector<double> series = f.read<double>("/observables/stress/value");
    REQUIRE(series.size() == kept_rows);
    bool equal = true;
    for (std::size_t k = 0; k < kept_rows; ++k)
        equal = equal && series[k] == value(k);
    CHECK(equal);
    const std::vector<std::uint32_t> grid = f.read<std::uint32_t>("/particles/grid/value");
    REQUIRE(grid.size() == grid_kept * 12);
    for (std::size_t r = 0; r < grid_kept; ++r)
        for (std::size_t e = 0; e < 12; ++e)
            CHECK(grid[12 * r + e] == cell(r, e));
    CHECK(f.read_text("/parameters/case_text") == "[loading]\nfinal_strain = 0.01\n");
    CHECK(f.read<std::uint32_t>("/bonds/id") == std::vector<std::uint32_t>{4, 8, 15});
    std::filesystem::remove(path);
}

TEST_CASE("the rebuilt file keeps growing where the checkpoint left it, with the digest carried on") {
    const std::string path = temp_path("grow");
    ColumnMarks marks = write_file(path);
    rebuild_cut_back(path, marks);
    {
        H5File f = H5File::open_existing(path);
        const ColumnMark m = marks.at("/observables/stress/value");
        H5Column<double> c = H5Column<double>::reopen(f, "/observables/stress/value", m.rows, m.digest);
        for (std::size_t k = kept_rows; k < written_rows; ++k)
            c.append(value(k));
        marks["/observables/stress/value"] = ColumnMark{c.size(), c.digest(), true};
        f.flush();
    }
    // the whole column, written in two runs, has the digest of the rows written at once
    std::vector<double> all(written_rows);
    for (std::size_t k = 0; k < written_rows; ++k)
        all[k] = value(k);
    CHECK(marks.at("/observables/stress/value").digest == digest_rows(0, all.data(), written_rows, sizeof(double)));
    rebuild_cut_back(path, marks);
    CHECK(H5File::open_read_only(path).read<double>("/observables/stress/value") == all);
    std::filesystem::remove(path);
}

TEST_CASE(
    "damage to the rows the checkpoint vouches for is refused, naming the dataset, and the file is left as it was") {
    const std::string path = temp_path("kept");
    const ColumnMarks marks = write_file(path);
    damage_row(path, 1200); // inside the kept rows
    const std::string before = bytes_of(path);
    std::string message;
    try {
        rebuild_cut_back(path, marks);
    } catch (const H5Error &e) {
        message = e.what();
    }
    CHECK(message.find("/observables/stress/value") != std::string::npos);
    CHECK(message.find("digest") != std::string::npos);
    CHECK(bytes_of(path) == before);
    CHECK_FALSE(std::filesystem::exists(path + ".rebuilding"));

    // a checkpoint without digests cannot vouch for rows a checksum rejects
    ColumnMarks unknown = marks;
    for (auto &[name, m] : unknown)
        m.digest_known = false;
    const std::string past = temp_path("unknown");
    write_file(past);
    damage_row(past, 1800);
    CHECK_THROWS_AS(rebuild_cut_back(past, unknown), H5Error);
    std::filesystem::remove(path);
    std::filesystem::remove(past);
}

TEST_CASE("a checkpoint that expects more rows than the file holds is refused") {
    const std::string path = temp_path("short");
    ColumnMarks marks = write_file(path);
    marks["/observables/stress/value"].rows = written_rows + 1;
    CHECK_THROWS_WITH_AS(rebuild_cut_back(path, marks), doctest::Contains("fewer than"), H5Error);
    marks["/observables/stress/value"].rows = kept_rows;
    marks["/observables/missing/value"] = ColumnMark{1, 0, true};
    CHECK_THROWS_WITH_AS(rebuild_cut_back(path, marks), doctest::Contains("/observables/missing/value is missing"),
                         H5Error);
    std::filesystem::remove(path);
}
