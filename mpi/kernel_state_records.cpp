#include "mpi/kernel_state_records.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace aedem {

namespace {

template <class T> void pack_map(const std::map<std::string, std::vector<T>> &m, std::vector<double> &out) {
    out.push_back(static_cast<double>(m.size()));
    for (const auto &[name, values] : m) {
        out.push_back(static_cast<double>(name.size()));
        for (char c : name)
            out.push_back(static_cast<double>(static_cast<unsigned char>(c)));
        out.push_back(static_cast<double>(values.size()));
        for (T v : values)
            out.push_back(static_cast<double>(v));
    }
}

class Reader {
  public:
    Reader(const double *at, const double *end) : at_(at), end_(end) {}
    double next() {
        if (at_ == end_)
            throw std::invalid_argument("kernel state record: cut short");
        return *at_++;
    }
    // a count of at most what is left to read
    std::size_t count() {
        const double v = next();
        if (!(v >= 0.0) || v != std::floor(v) || v > static_cast<double>(end_ - at_))
            throw std::invalid_argument("kernel state record: a malformed length");
        return static_cast<std::size_t>(v);
    }
    bool done() const { return at_ == end_; }

  private:
    const double *at_, *end_;
};

template <class T> void unpack_map(Reader &r, std::map<std::string, std::vector<T>> &m) {
    const std::size_t entries = r.count();
    for (std::size_t e = 0; e < entries; ++e) {
        std::string name(r.count(), ' ');
        for (char &c : name) {
            const double v = r.next();
            if (!(v >= 0.0 && v < 256.0) || v != std::floor(v))
                throw std::invalid_argument("kernel state record: a malformed name");
            c = static_cast<char>(static_cast<unsigned char>(v));
        }
        std::vector<T> &values = m[name];
        values.resize(r.count());
        for (T &v : values) {
            const double d = r.next();
            if constexpr (std::is_integral_v<T>) {
                if (!(d >= 0.0 && d <= static_cast<double>(std::numeric_limits<T>::max())) || d != std::floor(d))
                    throw std::invalid_argument("kernel state record: " + name + " holds a value that is not an index");
            }
            v = static_cast<T>(d);
        }
    }
}

} // namespace

void pack_state(const KernelState &k, std::vector<double> &out) {
    pack_map(k.indices, out);
    pack_map(k.reals, out);
}

KernelState unpack_state(const double *at, const double *end) {
    KernelState k;
    Reader r(at, end);
    unpack_map(r, k.indices);
    unpack_map(r, k.reals);
    if (!r.done())
        throw std::invalid_argument("kernel state record: values left over");
    return k;
}

} // namespace aedem
