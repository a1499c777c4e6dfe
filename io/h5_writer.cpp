#include "io/h5_writer.hpp"

#include "io/row_digest.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace aedem {

namespace {

// The innermost description on HDF5's error stack: what went wrong, where
// the outer entries only say which call failed.
herr_t innermost(unsigned, const H5E_error2_t *e, void *out) {
    auto &reason = *static_cast<std::string *>(out);
    if (reason.empty() && e->desc && *e->desc)
        reason = e->desc;
    return 0;
}
std::string failure(const std::string &what) {
    if (std::getenv("AEDEM_HDF5_TRACE"))
        H5Eprint2(H5E_DEFAULT, stderr);
    std::string reason;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &reason);
    return reason.empty() ? "HDF5: " + what : "HDF5: " + what + " (" + reason + ")";
}

void write_unit(hid_t obj, const std::string &unit) {
    const hid_t type = h5_check_id(H5Tcopy(H5T_C_S1), "string type");
    H5Tset_size(type, unit.size() + 1);
    H5Tset_strpad(type, H5T_STR_NULLTERM);
    H5Handle t{type, H5Tclose};
    H5Handle space{h5_check_id(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose};
    if (H5Aexists(obj, "unit") > 0)
        H5Adelete(obj, "unit");
    H5Handle attr{h5_check_id(H5Acreate2(obj, "unit", type, space.id, H5P_DEFAULT, H5P_DEFAULT), "unit attribute"),
                  H5Aclose};
    h5_check(H5Awrite(attr.id, type, unit.c_str()), "write unit");
}

std::string parent_of(const std::string &path) {
    const auto slash = path.find_last_of('/');
    return slash == 0 || slash == std::string::npos ? "/" : path.substr(0, slash);
}

} // namespace

void h5_check(herr_t status, const std::string &what) {
    if (status < 0)
        throw H5Error(failure(what));
}
hid_t h5_check_id(hid_t id, const std::string &what) {
    if (id < 0)
        throw H5Error(failure(what));
    return id;
}

namespace {

// A file written by a run is whole on disk at each flush and nowhere else: a
// kill -9 between two flushes must leave the last flushed state. HDF5 writes
// dirty metadata (object headers, chunk indices) whenever its metadata cache
// evicts, which a run with many growing datasets makes it do between flushes,
// so a kill could land on a half-updated index. With evictions off the cache
// holds every dirty entry until the next flush (a few kB per output
// interval here).
void metadata_written_at_flush_only(hid_t fapl) {
    H5AC_cache_config_t c;
    c.version = H5AC__CURR_CACHE_CONFIG_VERSION;
    if (H5Pget_mdc_config(fapl, &c) < 0)
        return;
    c.evictions_enabled = false;
    c.incr_mode = H5C_incr__off;
    c.flash_incr_mode = H5C_flash_incr__off;
    c.decr_mode = H5C_decr__off;
    H5Pset_mdc_config(fapl, &c);
}

} // namespace

H5File::H5File(const std::string &path) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    H5Handle fapl{h5_check_id(H5Pcreate(H5P_FILE_ACCESS), "file access list"), H5Pclose};
    H5Pset_file_locking(fapl.id, false, true);
    metadata_written_at_flush_only(fapl.id);
    path_ = path;
    errno = 0;
    file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id);
    if (file_ < 0)
        throw H5Error(fmt::format("{}: cannot create the HDF5 file{}", path,
                                  errno ? std::string(": ") + std::strerror(errno) : ""));
}

H5File H5File::open(const std::string &path, unsigned flags, const char *what) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    H5Handle fapl{h5_check_id(H5Pcreate(H5P_FILE_ACCESS), "file access list"), H5Pclose};
    H5Pset_file_locking(fapl.id, false, true);
    if (flags & H5F_ACC_RDWR)
        metadata_written_at_flush_only(fapl.id);
    H5File f;
    f.path_ = path;
    f.file_ = H5Fopen(path.c_str(), flags, fapl.id);
    if (f.file_ < 0)
        throw H5Error(fmt::format("{}: cannot open the HDF5 file{}", path, what));
    return f;
}

H5File H5File::open_existing(const std::string &path) {
    return open(path, H5F_ACC_RDWR, " for writing");
}

H5File H5File::open_read_only(const std::string &path) {
    return open(path, H5F_ACC_RDONLY, "");
}

namespace {
herr_t collect_dataset(hid_t, const char *name, const H5O_info_t *info, void *out) {
    if (info->type == H5O_TYPE_DATASET)
        static_cast<std::vector<std::string> *>(out)->push_back(std::string("/") + name);
    return 0;
}
} // namespace

std::vector<std::string> H5File::datasets() const {
    std::vector<std::string> out;
    h5_check(H5Ovisit2(file_, H5_INDEX_NAME, H5_ITER_INC, collect_dataset, &out, H5O_INFO_BASIC), "list datasets");
    return out;
}

std::string H5File::read_text(const std::string &path) const {
    if (!exists(path))
        throw H5Error(fmt::format("HDF5: {} is missing", path));
    H5Handle set{h5_check_id(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), "open " + path), H5Dclose};
    H5Handle type{h5_check_id(H5Dget_type(set.id), "type of " + path), H5Tclose};
    if (H5Tget_class(type.id) != H5T_STRING || H5Tis_variable_str(type.id) > 0)
        throw H5Error(fmt::format("HDF5: {} is not a fixed-length string", path));
    H5Handle space{h5_check_id(H5Dget_space(set.id), "space"), H5Sclose};
    if (H5Sget_simple_extent_npoints(space.id) != 1)
        throw H5Error(fmt::format("HDF5: {} is not a scalar string", path));
    const std::size_t size = H5Tget_size(type.id);
    if (size == 0 || size > (std::size_t(1) << 30))
        throw H5Error(fmt::format("HDF5: {} has an implausible size", path));
    std::string out(size, '\0');
    h5_check(H5Dread(set.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "read " + path);
    out.resize(out.find('\0') == std::string::npos ? out.size() : out.find('\0'));
    return out;
}

bool H5File::exists(const std::string &path) const {
    // every link on the way must exist
    std::size_t pos = 0;
    while ((pos = path.find('/', pos + 1)) != std::string::npos)
        if (H5Lexists(file_, path.substr(0, pos).c_str(), H5P_DEFAULT) <= 0)
            return false;
    return H5Lexists(file_, path.c_str(), H5P_DEFAULT) > 0;
}

void H5File::remove(const std::string &path) {
    if (exists(path))
        h5_check(H5Ldelete(file_, path.c_str(), H5P_DEFAULT), "delete " + path);
}

template <class T> std::vector<T> H5File::read(const std::string &path) const {
    if (!exists(path))
        throw H5Error(fmt::format("HDF5: {} is missing", path));
    H5Handle set{h5_check_id(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), "open " + path), H5Dclose};
    H5Handle space{h5_check_id(H5Dget_space(set.id), "space"), H5Sclose};
    const hssize_t n = H5Sget_simple_extent_npoints(space.id);
    std::vector<T> out(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
    if (!out.empty())
        h5_check(H5Dread(set.id, h5_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "read " + path);
    return out;
}

template std::vector<double> H5File::read(const std::string &) const;
template std::vector<std::int64_t> H5File::read(const std::string &) const;
template std::vector<std::uint32_t> H5File::read(const std::string &) const;
template std::vector<std::uint8_t> H5File::read(const std::string &) const;

H5File::~H5File() {
    if (file_ >= 0)
        H5Fclose(file_);
}

void H5File::ensure_group(const std::string &path) {
    if (path == "/" || path.empty())
        return;
    if (H5Lexists(file_, path.c_str(), H5P_DEFAULT) > 0)
        return;
    ensure_group(parent_of(path));
    H5Handle g{h5_check_id(H5Gcreate2(file_, path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "group " + path),
               H5Gclose};
}

void H5File::write_text(const std::string &path, const std::string &text) {
    ensure_group(parent_of(path));
    const hid_t type = h5_check_id(H5Tcopy(H5T_C_S1), "string type");
    H5Tset_size(type, text.size() + 1);
    H5Tset_cset(type, H5T_CSET_UTF8);
    H5Handle t{type, H5Tclose};
    H5Handle space{h5_check_id(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose};
    H5Handle set{h5_check_id(H5Dcreate2(file_, path.c_str(), type, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                             "dataset " + path),
                 H5Dclose};
    h5_check(H5Dwrite(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str()), "write " + path);
    write_unit(set.id, "text");
}

void H5File::write_text_list(const std::string &path, const std::vector<std::string> &items) {
    ensure_group(parent_of(path));
    std::size_t width = 1;
    for (const std::string &x : items)
        width = std::max(width, x.size() + 1);
    std::string packed(items.size() * width, '\0');
    for (std::size_t k = 0; k < items.size(); ++k)
        packed.replace(k * width, items[k].size(), items[k]);
    const hid_t type = h5_check_id(H5Tcopy(H5T_C_S1), "string type");
    H5Tset_size(type, width);
    H5Tset_cset(type, H5T_CSET_UTF8);
    H5Handle t{type, H5Tclose};
    const hsize_t dims[1] = {static_cast<hsize_t>(items.size())};
    H5Handle space{h5_check_id(H5Screate_simple(1, dims, nullptr), "list space"), H5Sclose};
    H5Handle set{h5_check_id(H5Dcreate2(file_, path.c_str(), type, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                             "dataset " + path),
                 H5Dclose};
    if (!items.empty())
        h5_check(H5Dwrite(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data()), "write " + path);
    write_unit(set.id, "text");
}

std::vector<std::string> H5File::read_text_list(const std::string &path) const {
    if (!exists(path))
        throw H5Error(fmt::format("HDF5: {} is missing", path));
    H5Handle set{h5_check_id(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), "open " + path), H5Dclose};
    H5Handle type{h5_check_id(H5Dget_type(set.id), "type of " + path), H5Tclose};
    if (H5Tget_class(type.id) != H5T_STRING || H5Tis_variable_str(type.id) > 0)
        throw H5Error(fmt::format("HDF5: {} is not a list of fixed-length strings", path));
    H5Handle space{h5_check_id(H5Dget_space(set.id), "space"), H5Sclose};
    if (H5Sget_simple_extent_ndims(space.id) != 1)
        throw H5Error(fmt::format("HDF5: {} is not a list", path));
    const std::size_t n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.id));
    const std::size_t width = H5Tget_size(type.id);
    if (width == 0 || width > (std::size_t(1) << 24) || n > (std::size_t(1) << 20))
        throw H5Error(fmt::format("HDF5: {} has an implausible size", path));
    std::string packed(n * width, '\0');
    if (n)
        h5_check(H5Dread(set.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data()), "read " + path);
    std::vector<std::string> out;
    for (std::size_t k = 0; k < n; ++k) {
        std::string item = packed.substr(k * width, width);
        item.resize(item.find('\0') == std::string::npos ? item.size() : item.find('\0'));
        out.push_back(std::move(item));
    }
    return out;
}

template <class T>
void H5File::write_array(const std::string &path, const std::vector<T> &data, const std::string &unit,
                         std::size_t columns) {
    ensure_group(parent_of(path));
    const hsize_t dims[2] = {static_cast<hsize_t>(data.size() / columns), static_cast<hsize_t>(columns)};
    H5Handle space{h5_check_id(H5Screate_simple(columns == 1 ? 1 : 2, dims, nullptr), "space"), H5Sclose};
    // one checksummed chunk (HDF5 filters need chunks; an empty array has none to check)
    H5Handle dcpl{h5_check_id(H5Pcreate(H5P_DATASET_CREATE), "dcpl"), H5Pclose};
    if (!data.empty()) {
        h5_check(H5Pset_chunk(dcpl.id, columns == 1 ? 1 : 2, dims), "chunk");
        h5_check(H5Pset_fletcher32(dcpl.id), "checksum");
    }
    H5Handle set{h5_check_id(H5Dcreate2(file_, path.c_str(), h5_type<T>(), space.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT),
                             "dataset " + path),
                 H5Dclose};
    if (!data.empty())
        h5_check(H5Dwrite(set.id, h5_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "write " + path);
    write_unit(set.id, unit);
}

template void H5File::write_array(const std::string &, const std::vector<double> &, const std::string &, std::size_t);
template void H5File::write_array(const std::string &, const std::vector<std::int64_t> &, const std::string &,
                                  std::size_t);
template void H5File::write_array(const std::string &, const std::vector<std::uint32_t> &, const std::string &,
                                  std::size_t);
template void H5File::write_array(const std::string &, const std::vector<std::uint8_t> &, const std::string &,
                                  std::size_t);

void H5File::set_attribute(const std::string &object, const std::string &name, const std::string &value) {
    H5Handle obj{h5_check_id(H5Oopen(file_, object.c_str(), H5P_DEFAULT), "open " + object), H5Oclose};
    if (H5Aexists(obj.id, name.c_str()) > 0)
        H5Adelete(obj.id, name.c_str());
    const hid_t type = h5_check_id(H5Tcopy(H5T_C_S1), "string type");
    H5Tset_size(type, value.size() + 1);
    H5Handle t{type, H5Tclose};
    H5Handle space{h5_check_id(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose};
    H5Handle attr{
        h5_check_id(H5Acreate2(obj.id, name.c_str(), type, space.id, H5P_DEFAULT, H5P_DEFAULT), "attribute " + name),
        H5Aclose};
    h5_check(H5Awrite(attr.id, type, value.c_str()), "write attribute " + name);
}

void H5File::set_attribute(const std::string &object, const std::string &name, double value) {
    H5Handle obj{h5_check_id(H5Oopen(file_, object.c_str(), H5P_DEFAULT), "open " + object), H5Oclose};
    if (H5Aexists(obj.id, name.c_str()) > 0)
        H5Adelete(obj.id, name.c_str());
    H5Handle space{h5_check_id(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose};
    H5Handle attr{h5_check_id(H5Acreate2(obj.id, name.c_str(), H5T_NATIVE_DOUBLE, space.id, H5P_DEFAULT, H5P_DEFAULT),
                              "attribute " + name),
                  H5Aclose};
    h5_check(H5Awrite(attr.id, H5T_NATIVE_DOUBLE, &value), "write attribute " + name);
}

void H5File::flush() {
    errno = 0;
    if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0)
        throw H5Error(fmt::format("{}: cannot write to the disk: {}", path_,
                                  errno ? std::strerror(errno) : "the HDF5 library refused the flush"));
}

template <class T>
H5Column<T>::H5Column(H5File &file, const std::string &path, const std::string &unit, std::vector<std::size_t> row) {
    file.ensure_group(parent_of(path));
    const int rank = 1 + static_cast<int>(row.size());
    std::vector<hsize_t> dims(rank, 0), maxdims(rank, H5S_UNLIMITED), chunk(rank, 1024);
    for (std::size_t d = 0; d < row.size(); ++d) {
        dims[d + 1] = maxdims[d + 1] = chunk[d + 1] = row[d];
        row_elements_ *= row[d];
    }
    // about 8 k values per chunk: one row of a snapshot series, hundreds of rows of a sensor record
    if (!row.empty())
        chunk[0] = std::max<hsize_t>(1, 8192 / row_elements_);
    H5Handle space{h5_check_id(H5Screate_simple(rank, dims.data(), maxdims.data()), "space"), H5Sclose};
    H5Handle dcpl{h5_check_id(H5Pcreate(H5P_DATASET_CREATE), "dcpl"), H5Pclose};
    h5_check(H5Pset_chunk(dcpl.id, rank, chunk.data()), "chunk");
    // a checksum per chunk: damaged bytes make the read fail instead of returning wrong numbers
    h5_check(H5Pset_fletcher32(dcpl.id), "checksum");
    set_ = h5_check_id(H5Dcreate2(file.id(), path.c_str(), h5_type<T>(), space.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT),
                       "dataset " + path);
    write_unit(set_, unit);
}

template <class T>
H5Column<T> H5Column<T>::reopen(H5File &file, const std::string &path, std::size_t rows, std::uint64_t digest) {
    if (!file.exists(path))
        throw H5Error(fmt::format("HDF5: {} is missing", path));
    H5Column c;
    c.set_ = h5_check_id(H5Dopen2(file.id(), path.c_str(), H5P_DEFAULT), "open " + path);
    H5Handle space{h5_check_id(H5Dget_space(c.set_), "space"), H5Sclose};
    const int rank = H5Sget_simple_extent_ndims(space.id);
    std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 1)));
    H5Sget_simple_extent_dims(space.id, dims.data(), nullptr);
    for (int d = 1; d < rank; ++d)
        c.row_elements_ *= dims[static_cast<std::size_t>(d)];
    if (dims[0] < rows)
        throw H5Error(
            fmt::format("HDF5: {} has {} rows, fewer than the {} the checkpoint expects", path, dims[0], rows));
    dims[0] = rows;
    h5_check(H5Dset_extent(c.set_, dims.data()), "truncate " + path);
    c.size_ = rows;
    c.digest_ = digest;
    return c;
}

template <class T> H5Column<T>::~H5Column() {
    if (set_ >= 0)
        H5Dclose(set_);
}

template <class T> H5Column<T> &H5Column<T>::operator=(H5Column &&o) noexcept {
    if (this != &o) {
        if (set_ >= 0)
            H5Dclose(set_);
        set_ = o.set_;
        size_ = o.size_;
        row_elements_ = o.row_elements_;
        digest_ = o.digest_;
        o.set_ = -1;
    }
    return *this;
}

template <class T> void H5Column<T>::append(const T *values, std::size_t n) {
    if (n == 0)
        return;
    H5Handle old_space{h5_check_id(H5Dget_space(set_), "space"), H5Sclose};
    const int rank = H5Sget_simple_extent_ndims(old_space.id);
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), start(dims.size(), 0);
    H5Sget_simple_extent_dims(old_space.id, dims.data(), nullptr);
    std::vector<hsize_t> count = dims;
    count[0] = n;
    start[0] = size_;
    dims[0] = size_ + n;
    h5_check(H5Dset_extent(set_, dims.data()), "extend");
    H5Handle file_space{h5_check_id(H5Dget_space(set_), "space"), H5Sclose};
    h5_check(H5Sselect_hyperslab(file_space.id, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
             "select");
    H5Handle mem{h5_check_id(H5Screate_simple(rank, count.data(), nullptr), "memory space"), H5Sclose};
    h5_check(H5Dwrite(set_, h5_type<T>(), mem.id, file_space.id, H5P_DEFAULT, values), "append");
    size_ += n;
    digest_ = digest_rows(digest_, values, n, row_elements_ * sizeof(T));
}

template class H5Column<double>;
template class H5Column<std::int64_t>;
template class H5Column<std::uint32_t>;
template class H5Column<std::uint8_t>;

} // namespace aedem
