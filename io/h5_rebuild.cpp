#include "io/h5_rebuild.hpp"

#include "io/h5_writer.hpp"
#include "io/row_digest.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <vector>

namespace aedem {

namespace {

struct AttributeCopy {
    hid_t to;
    std::string object;
};

herr_t copy_attribute(hid_t from, const char *name, const H5A_info_t *, void *data) {
    const auto &c = *static_cast<AttributeCopy *>(data);
    const std::string what = fmt::format("attribute {} of {}", name, c.object);
    H5Handle attr{h5_check_id(H5Aopen(from, name, H5P_DEFAULT), "open " + what), H5Aclose};
    H5Handle type{h5_check_id(H5Aget_type(attr.id), "type of " + what), H5Tclose};
    H5Handle space{h5_check_id(H5Aget_space(attr.id), "space of " + what), H5Sclose};
    const hssize_t n = H5Sget_simple_extent_npoints(space.id);
    std::vector<unsigned char> bytes(static_cast<std::size_t>(std::max<hssize_t>(n, 0)) * H5Tget_size(type.id) + 1);
    h5_check(H5Aread(attr.id, type.id, bytes.data()), "read " + what);
    H5Handle out{h5_check_id(H5Acreate2(c.to, name, type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), "create " + what),
                 H5Aclose};
    h5_check(H5Awrite(out.id, type.id, bytes.data()), "write " + what);
    return 0;
}

void copy_attributes(hid_t from, hid_t to, const std::string &object) {
    AttributeCopy c{to, object};
    hsize_t index = 0;
    h5_check(H5Aiterate2(from, H5_INDEX_NAME, H5_ITER_INC, &index, copy_attribute, &c), "attributes of " + object);
}

class Rebuild {
  public:
    Rebuild(hid_t from, hid_t to, const ColumnMarks &marks) : from_(from), to_(to), marks_(marks) {}

    void object(const std::string &name, H5O_type_t type) {
        const std::string path = name == "." ? "/" : "/" + name;
        if (type == H5O_TYPE_GROUP) {
            H5Handle in{h5_check_id(H5Gopen2(from_, path.c_str(), H5P_DEFAULT), "open " + path), H5Gclose};
            H5Handle out{path == "/" ? h5_check_id(H5Gopen2(to_, "/", H5P_DEFAULT), "open /")
                                     : h5_check_id(H5Gcreate2(to_, path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                                                   "group " + path),
                         H5Gclose};
            copy_attributes(in.id, out.id, path);
        } else if (type == H5O_TYPE_DATASET) {
            dataset(path);
        } else {
            throw H5Error(fmt::format("HDF5: {} is neither a group nor a dataset", path));
        }
    }

  private:
    void dataset(const std::string &path) {
        H5Handle in{h5_check_id(H5Dopen2(from_, path.c_str(), H5P_DEFAULT), "open " + path), H5Dclose};
        H5Handle file_type{h5_check_id(H5Dget_type(in.id), "type of " + path), H5Tclose};
        H5Handle type{h5_check_id(H5Tget_native_type(file_type.id, H5T_DIR_ASCEND), "native type of " + path),
                      H5Tclose};
        H5Handle space{h5_check_id(H5Dget_space(in.id), "space of " + path), H5Sclose};
        H5Handle dcpl{h5_check_id(H5Dget_create_plist(in.id), "creation list of " + path), H5Pclose};
        const int rank = H5Sget_simple_extent_ndims(space.id);
        h5_check(rank, "rank of " + path);
        std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 1)), 1), maxdims = dims;
        if (rank > 0)
            H5Sget_simple_extent_dims(space.id, dims.data(), maxdims.data());
        const auto mark = marks_.find(path);
        if (mark != marks_.end()) {
            if (rank < 1)
                throw H5Error(fmt::format("HDF5: {} is a scalar, the checkpoint records rows of it", path));
            if (dims[0] < mark->second.rows)
                throw H5Error(fmt::format("HDF5: {} has {} rows, fewer than the {} the checkpoint expects", path,
                                          dims[0], mark->second.rows));
            dims[0] = mark->second.rows;
        }
        H5Handle out_space{rank > 0 ? h5_check_id(H5Screate_simple(rank, dims.data(), maxdims.data()), "space " + path)
                                    : h5_check_id(H5Screate(H5S_SCALAR), "space " + path),
                           H5Sclose};
        H5Handle out{
            h5_check_id(H5Dcreate2(to_, path.c_str(), file_type.id, out_space.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT),
                        "dataset " + path),
            H5Dclose};
        copy_attributes(in.id, out.id, path);
        if (mark == marks_.end()) {
            copy_rows(in.id, out.id, type.id, rank, dims, true, path);
            return;
        }
        const ColumnMark &m = mark->second;
        std::uint64_t digest = 0;
        bool read = true;
        try {
            digest = copy_rows(in.id, out.id, type.id, rank, dims, true, path);
        } catch (const H5Error &) {
            // a chunk whose checksum fails may still hold the kept rows intact:
            // the digest, not the checksum, then says whether they are
            if (!m.digest_known)
                throw;
            read = false;
        }
        if (!read)
            digest = copy_rows(in.id, out.id, type.id, rank, dims, false, path);
        if (m.digest_known && digest != m.digest)
            throw H5Error(fmt::format("HDF5: {}: its first {} rows are not the rows the run wrote (their digest "
                                      "differs from the checkpoint's): the file is damaged",
                                      path, m.rows));
    }

    // Copies the rows [0, dims[0]) in blocks of at most 64 MB; returns their digest.
    static std::uint64_t copy_rows(hid_t in, hid_t out, hid_t type, int rank, const std::vector<hsize_t> &dims,
                                   bool checksums, const std::string &path) {
        H5Handle dxpl{h5_check_id(H5Pcreate(H5P_DATASET_XFER), "transfer list"), H5Pclose};
        h5_check(H5Pset_edc_check(dxpl.id, checksums ? H5Z_ENABLE_EDC : H5Z_DISABLE_EDC), "checksum setting");
        const std::size_t element = H5Tget_size(type);
        if (rank == 0) {
            std::vector<unsigned char> bytes(element);
            h5_check(H5Dread(in, type, H5S_ALL, H5S_ALL, dxpl.id, bytes.data()), "read " + path);
            h5_check(H5Dwrite(out, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()), "write " + path);
            return digest_rows(0, bytes.data(), 1, element);
        }
        std::size_t row_bytes = element;
        for (int d = 1; d < rank; ++d)
            row_bytes *= dims[static_cast<std::size_t>(d)];
        const hsize_t rows = dims[0];
        if (rows == 0 || row_bytes == 0)
            return 0;
        const hsize_t block = std::max<hsize_t>(1, (std::size_t(64) << 20) / row_bytes);
        std::vector<unsigned char> bytes(static_cast<std::size_t>(std::min(block, rows)) * row_bytes);
        H5Handle in_space{h5_check_id(H5Dget_space(in), "space of " + path), H5Sclose};
        H5Handle out_space{h5_check_id(H5Dget_space(out), "space of " + path), H5Sclose};
        std::uint64_t digest = 0;
        std::vector<hsize_t> start(dims.size(), 0), count = dims;
        for (hsize_t r = 0; r < rows; r += block) {
            start[0] = r;
            count[0] = std::min(block, rows - r);
            H5Handle mem{h5_check_id(H5Screate_simple(rank, count.data(), nullptr), "memory space"), H5Sclose};
            h5_check(H5Sselect_hyperslab(in_space.id, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
                     "select " + path);
            h5_check(H5Sselect_hyperslab(out_space.id, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
                     "select " + path);
            h5_check(H5Dread(in, type, mem.id, in_space.id, dxpl.id, bytes.data()), "read " + path);
            h5_check(H5Dwrite(out, type, mem.id, out_space.id, H5P_DEFAULT, bytes.data()), "write " + path);
            digest = digest_rows(digest, bytes.data(), static_cast<std::size_t>(count[0]), row_bytes);
        }
        return digest;
    }

    hid_t from_, to_;
    const ColumnMarks &marks_;
};

struct Visit {
    Rebuild *rebuild;
    std::string error;
};

herr_t visit_object(hid_t, const char *name, const H5O_info_t *info, void *data) {
    auto &v = *static_cast<Visit *>(data);
    try {
        v.rebuild->object(name, info->type);
    } catch (const H5Error &e) {
        v.error = e.what();
        return -1;
    }
    return 0;
}

} // namespace

void rebuild_cut_back(const std::string &path, const ColumnMarks &marks) {
    const std::string fresh = path + ".rebuilding";
    std::error_code ec;
    std::filesystem::remove(fresh, ec); // a rebuild killed earlier
    // the copy is about the size of the file (less what the cut drops)
    const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
    const std::filesystem::path folder = std::filesystem::absolute(path).parent_path();
    const std::filesystem::space_info space = std::filesystem::space(folder, ec);
    if (!ec && space.available < bytes)
        throw H5Error(fmt::format("{}: resuming writes it anew, which needs {:.0f} MB free in {}; {:.0f} MB are", path,
                                  static_cast<double>(bytes) / 1e6, folder.string(),
                                  static_cast<double>(space.available) / 1e6));
    try {
        {
            const H5File from = H5File::open_read_only(path);
            H5File to(fresh);
            for (const auto &[name, mark] : marks)
                if (!from.exists(name))
                    throw H5Error(
                        fmt::format("HDF5: {} is missing (the checkpoint records {} rows of it)", name, mark.rows));
            Rebuild rebuild(from.id(), to.id(), marks);
            Visit v{&rebuild, {}};
            if (H5Ovisit2(from.id(), H5_INDEX_NAME, H5_ITER_INC, visit_object, &v, H5O_INFO_BASIC) < 0)
                throw H5Error(v.error.empty() ? std::string("HDF5: cannot list the objects") : v.error);
            to.flush();
        }
        std::filesystem::rename(fresh, path);
    } catch (...) {
        std::filesystem::remove(fresh, ec);
        throw;
    }
}

} // namespace aedem
