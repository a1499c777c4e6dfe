#pragma once
// Thin RAII layer over the HDF5 C API: groups, string/array datasets with a
// `unit` attribute, and appendable 1-D columns. Every failure throws.
#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace aedem {

struct H5Error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Throw H5Error("HDF5: what (HDF5's innermost reason)") on a failed call.
void h5_check(herr_t status, const std::string &what);
hid_t h5_check_id(hid_t id, const std::string &what);

// An HDF5 id closed with its own close function when it goes out of scope.
struct H5Handle {
    hid_t id = -1;
    herr_t (*close)(hid_t) = nullptr;
    ~H5Handle() {
        if (id >= 0 && close)
            close(id);
    }
};

template <class T> hid_t h5_type();
template <> inline hid_t h5_type<double>() {
    return H5T_NATIVE_DOUBLE;
}
template <> inline hid_t h5_type<std::int64_t>() {
    return H5T_NATIVE_INT64;
}
template <> inline hid_t h5_type<std::uint32_t>() {
    return H5T_NATIVE_UINT32;
}
template <> inline hid_t h5_type<std::uint8_t>() {
    return H5T_NATIVE_UINT8;
}

class H5File {
  public:
    // Creates (truncates) the file. File locking is off so h5py can read the
    // file while a run is still writing it (after each flush).
    explicit H5File(const std::string &path);
    // Opens an existing file for reading and writing.
    static H5File open_existing(const std::string &path);
    static H5File open_read_only(const std::string &path);
    ~H5File();
    H5File(const H5File &) = delete;
    H5File &operator=(const H5File &) = delete;
    H5File(H5File &&o) noexcept : file_(o.file_), path_(std::move(o.path_)) { o.file_ = -1; }

    hid_t id() const { return file_; }
    void ensure_group(const std::string &path);
    void write_text(const std::string &path, const std::string &text);
    // A 1-D dataset of fixed-length strings (h5py: an array of bytes); items may hold any character but NUL.
    void write_text_list(const std::string &path, const std::vector<std::string> &items);
    template <class T>
    void write_array(const std::string &path, const std::vector<T> &data, const std::string &unit,
                     std::size_t columns = 1);
    void set_attribute(const std::string &object, const std::string &name, const std::string &value);
    void set_attribute(const std::string &object, const std::string &name, double value);
    void flush();

    bool exists(const std::string &path) const;
    void remove(const std::string &path); // unlinks a dataset or group if present
    template <class T> std::vector<T> read(const std::string &path) const;
    std::int64_t read_integer(const std::string &path) const {
        const std::vector<std::int64_t> v = read<std::int64_t>(path);
        if (v.empty())
            throw H5Error("HDF5: " + path + " is empty (a value was expected)");
        return v[0];
    }
    double read_scalar(const std::string &path) const {
        const std::vector<double> v = read<double>(path);
        if (v.empty())
            throw H5Error("HDF5: " + path + " is empty (a value was expected)");
        return v[0];
    }
    // Paths of every dataset in the file.
    std::vector<std::string> datasets() const;
    // A scalar string dataset written by write_text.
    std::string read_text(const std::string &path) const;
    std::vector<std::string> read_text_list(const std::string &path) const;

  private:
    H5File() = default;
    static H5File open(const std::string &path, unsigned flags, const char *what);
    hid_t file_ = -1;
    std::string path_;
};

// An appendable dataset of rows: 1-D when `row` is empty, else [rows][row...]
// (a snapshot series [T][N][3] has row {N, 3}). Chunked, unlimited in rows.
template <class T> class H5Column {
  public:
    H5Column() = default;
    H5Column(H5File &file, const std::string &path, const std::string &unit, std::vector<std::size_t> row = {});
    // Opens an existing column and cuts it back to `rows` rows (resuming a
    // run); `digest` is what digest_rows gave for those rows.
    static H5Column reopen(H5File &file, const std::string &path, std::size_t rows, std::uint64_t digest);
    ~H5Column();
    H5Column(H5Column &&o) noexcept : set_(o.set_), size_(o.size_), row_elements_(o.row_elements_), digest_(o.digest_) {
        o.set_ = -1;
    }
    H5Column &operator=(H5Column &&o) noexcept;
    H5Column(const H5Column &) = delete;
    // Appends n rows (n x row_elements values).
    void append(const T *values, std::size_t n);
    void append(T v) { append(&v, 1); }
    std::size_t size() const { return size_; }
    std::size_t row_elements() const { return row_elements_; }
    // The digest of every row appended so far (io/row_digest.hpp).
    std::uint64_t digest() const { return digest_; }

  private:
    hid_t set_ = -1;
    std::size_t size_ = 0;
    std::size_t row_elements_ = 1;
    std::uint64_t digest_ = 0;
};

extern template class H5Column<double>;
extern template class H5Column<std::int64_t>;
extern template class H5Column<std::uint32_t>;
extern template class H5Column<std::uint8_t>;

} // namespace aedem
