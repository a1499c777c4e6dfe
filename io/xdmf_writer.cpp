#include "io/xdmf_writer.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace aedem {

namespace {

std::string h5_item(const std::string &h5, const std::string &dataset, const std::string &dims, const char *type,
                    int precision) {
    return fmt::format(R"(<DataItem Dimensions="{}" NumberType="{}" Precision="{}" Format="HDF">{}:{}</DataItem>)",
                       dims, type, precision, h5, dataset);
}

// Row `row` of a [rows][cols...] dataset, as an XDMF hyperslab.
std::string slab(const std::string &h5, const std::string &dataset, std::size_t rows, std::size_t row, std::size_t n,
                 std::size_t cols, const char *type, int precision) {
    const std::string out_dims = cols > 1 ? fmt::format("{} {}", n, cols) : fmt::format("{}", n);
    const std::string all_dims = cols > 1 ? fmt::format("{} {} {}", rows, n, cols) : fmt::format("{} {}", rows, n);
    const std::string sel =
        cols > 1 ? fmt::format("{} 0 0 1 1 1 1 {} {}", row, n, cols) : fmt::format("{} 0 1 1 1 {}", row, n);
    const std::string sel_dims = cols > 1 ? "3 3" : "3 2";
    return fmt::format(
        R"(<DataItem ItemType="HyperSlab" Dimensions="{}" Type="HyperSlab"><DataItem Dimensions="{}" Format="XML">{}</DataItem>{}</DataItem>)",
        out_dims, sel_dims, sel, h5_item(h5, dataset, all_dims, type, precision));
}

// Rows [offset, offset + n) of a 1-D or [rows][cols] dataset.
std::string range(const std::string &h5, const std::string &dataset, std::size_t total, std::size_t offset,
                  std::size_t n, std::size_t cols, const char *type, int precision) {
    const std::string out_dims = cols > 1 ? fmt::format("{} {}", n, cols) : fmt::format("{}", n);
    const std::string all_dims = cols > 1 ? fmt::format("{} {}", total, cols) : fmt::format("{}", total);
    const std::string sel =
        cols > 1 ? fmt::format("{} 0 1 1 {} {}", offset, n, cols) : fmt::format("{} 1 {}", offset, n);
    const std::string sel_dims = cols > 1 ? "3 2" : "3 1";
    return fmt::format(
        R"(<DataItem ItemType="HyperSlab" Dimensions="{}" Type="HyperSlab"><DataItem Dimensions="{}" Format="XML">{}</DataItem>{}</DataItem>)",
        out_dims, sel_dims, sel, h5_item(h5, dataset, all_dims, type, precision));
}

std::string attribute(const std::string &name, const char *center, const char *kind, const std::string &item) {
    return fmt::format(R"(        <Attribute Name="{}" Center="{}" AttributeType="{}">{}</Attribute>
)",
                       name, center, kind, item);
}

} // namespace

void write_xdmf(const std::string &xdmf_path, const std::string &h5, const ResultsFile &results) {
    const std::vector<SnapshotEntry> &snaps = results.snapshots();
    const OutputContent &content = results.content();
    const std::size_t n = results.particle_count(), nb = results.bond_count(), t = snaps.size();
    std::size_t contacts_total = 0;
    for (const SnapshotEntry &e : snaps)
        contacts_total += e.contact_count;
    const std::string ps = "/particles/specimen/";
    std::string out = R"(<?xml version="1.0" ?>
<!-- written by aedem; the data live in results.h5 (H5MD layout, see the README) -->
<Xdmf Version="2.0">
  <Domain>
    <Grid Name="aedem" GridType="Collection" CollectionType="Temporal">
)";
    for (std::size_t k = 0; k < t; ++k) {
        const SnapshotEntry &e = snaps[k];
        const std::string geometry = fmt::format(R"(        <Geometry GeometryType="XYZ">{}</Geometry>
)",
                                                 slab(h5, ps + "position/value", t, k, n, 3, "Float", 8));
        out += fmt::format(R"(    <Grid Name="step {}" GridType="Collection" CollectionType="Spatial">
      <Time Value="{:.17g}"/>
      <Grid Name="particles" GridType="Uniform">
        <Topology TopologyType="Polyvertex" NumberOfElements="{}" NodesPerElement="1"/>
)",
                           e.step, e.time, n);
        out += geometry;
        out += attribute("radius", "Node", "Scalar", h5_item(h5, ps + "radius", fmt::format("{}", n), "Float", 8));
        out += attribute("id", "Node", "Scalar", h5_item(h5, ps + "id", fmt::format("{}", n), "UInt", 4));
        out += attribute("velocity", "Node", "Vector", slab(h5, ps + "velocity/value", t, k, n, 3, "Float", 8));
        out += attribute("angular_velocity", "Node", "Vector",
                         slab(h5, ps + "angular_velocity/value", t, k, n, 3, "Float", 8));
        out += attribute("damage", "Node", "Scalar", slab(h5, ps + "damage/value", t, k, n, 1, "Float", 8));
        out += attribute("broken_bonds", "Node", "Scalar", slab(h5, ps + "broken_bonds/value", t, k, n, 1, "UInt", 4));
        out += "      </Grid>\n";
        if (content.bonds && nb > 0) {
            out += fmt::format(R"(      <Grid Name="bonds" GridType="Uniform">
        <Topology TopologyType="Polyline" NumberOfElements="{}" NodesPerElement="2">{}</Topology>
)",
                               nb, h5_item(h5, "/connectivity/bonds", fmt::format("{} 2", nb), "UInt", 4));
            out += geometry;
            out += attribute("normal_force", "Cell", "Scalar",
                             slab(h5, "/bonds/normal_force/value", t, k, nb, 1, "Float", 8));
            out += attribute("shear_force", "Cell", "Scalar",
                             slab(h5, "/bonds/shear_force/value", t, k, nb, 1, "Float", 8));
            out += attribute("damage", "Cell", "Scalar", slab(h5, "/bonds/damage/value", t, k, nb, 1, "Float", 8));
            out += attribute("broken", "Cell", "Scalar", slab(h5, "/bonds/broken/value", t, k, nb, 1, "UChar", 1));
            out += "      </Grid>\n";
        }
        if (content.contacts && e.contact_count > 0) {
            out += fmt::format(
                R"(      <Grid Name="contacts" GridType="Uniform">
        <Topology TopologyType="Polyline" NumberOfElements="{}" NodesPerElement="2">{}</Topology>
)",
                e.contact_count,
                range(h5, "/contacts/pairs", contacts_total, e.contact_offset, e.contact_count, 2, "UInt", 4));
            out += geometry;
            out += attribute(
                "normal_force", "Cell", "Scalar",
                range(h5, "/contacts/normal_force", contacts_total, e.contact_offset, e.contact_count, 1, "Float", 8));
            out += attribute("tangential_force", "Cell", "Scalar",
                             range(h5, "/contacts/tangential_force", contacts_total, e.contact_offset, e.contact_count,
                                   1, "Float", 8));
            out += "      </Grid>\n";
        }
        out += "    </Grid>\n";
    }
    out += "    </Grid>\n  </Domain>\n</Xdmf>\n";
    const std::string tmp = xdmf_path + ".tmp";
    {
        std::ofstream f(tmp, std::ios::trunc);
        f << out;
        if (!f.flush())
            throw H5Error(fmt::format("{}: cannot write the XDMF sidecar", tmp));
    }
    std::filesystem::rename(tmp, xdmf_path);
}

} // namespace aedem
