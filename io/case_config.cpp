#include "io/case_config.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace aedem {

namespace {

std::string where_of(const std::string &file, const toml::source_region &r) {
    return fmt::format("{}:{}:{}", file, r.begin.line, r.begin.column);
}

std::string format_real(double v) {
    std::string s = fmt::format("{:.17g}", v);
    if (s.find_first_of(".eEni") == std::string::npos)
        s += ".0";
    return s;
}

std::string quote(const std::string &s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\')
            out += '\\';
        if (c == '\n') {
            out += "\\n";
            continue;
        }
        out += c;
    }
    return out + "\"";
}

} // namespace

struct CaseLoader {
    CaseConfig &cfg;

    [[noreturn]] static void error(const std::string &where, const std::string &key, const std::string &msg) {
        throw CaseError(fmt::format("{}: key '{}': {}", where, key, msg));
    }

    static double as_number(const toml::node &n, const KeyDef &def, const std::string &where) {
        if (auto v = n.value_exact<std::int64_t>())
            return static_cast<double>(*v);
        if (auto v = n.value_exact<double>())
            return *v;
        error(where, def.path, fmt::format("expected {}, got {}", type_name(def.type), toml_type(n)));
    }

    static std::string toml_type(const toml::node &n) {
        switch (n.type()) {
        case toml::node_type::string:
            return "a string";
        case toml::node_type::integer:
            return "an integer";
        case toml::node_type::floating_point:
            return "a number";
        case toml::node_type::boolean:
            return "a boolean";
        case toml::node_type::array:
            return "an array";
        case toml::node_type::table:
            return "a table";
        default:
            return "a date or time";
        }
    }

    static void check_range(double v, const KeyDef &def, const std::string &where) {
        if (!std::isfinite(v))
            error(where, def.path, fmt::format("{} is not a finite number", v));
        const bool low = def.min_exclusive ? v <= def.min : v < def.min;
        if (low || v > def.max)
            error(where, def.path,
                  fmt::format("{} is out of range {}{}, {}] ({})", format_real(v), def.min_exclusive ? "(" : "[",
                              format_real(def.min), format_real(def.max),
                              def.unit.empty() ? "no unit" : "unit " + def.unit));
    }

    static ConfigValue convert(const toml::node &n, const KeyDef &def, const std::string &where) {
        ConfigValue v;
        v.type = def.type;
        v.where = where;
        v.given = true;
        switch (def.type) {
        case KeyType::real:
            v.real = as_number(n, def, where);
            check_range(v.real, def, where);
            break;
        case KeyType::integer: {
            auto i = n.value_exact<std::int64_t>();
            if (!i)
                error(where, def.path, fmt::format("expected an integer, got {}", toml_type(n)));
            check_range(static_cast<double>(*i), def, where);
            v.integer = *i;
            break;
        }
        case KeyType::boolean: {
            auto b = n.value_exact<bool>();
            if (!b)
                error(where, def.path, fmt::format("expected true or false, got {}", toml_type(n)));
            v.boolean = *b;
            break;
        }
        case KeyType::string: {
            auto s = n.value_exact<std::string>();
            if (!s)
                error(where, def.path, fmt::format("expected a string, got {}", toml_type(n)));
            if (!def.choices.empty()) {
                bool ok = false;
                for (const auto &c : def.choices)
                    ok = ok || c == *s;
                if (!ok) {
                    std::string list;
                    for (const auto &c : def.choices)
                        list += fmt::format("{}{}", list.empty() ? "" : ", ", quote(c));
                    error(where, def.path, fmt::format("\"{}\" is not one of {}", *s, list));
                }
            }
            v.text = *s;
            break;
        }
        case KeyType::real_array: {
            const toml::array *a = n.as_array();
            if (!a)
                error(where, def.path, fmt::format("expected an array of numbers, got {}", toml_type(n)));
            if (def.array_length && a->size() != def.array_length)
                error(where, def.path, fmt::format("expected {} numbers, got {}", def.array_length, a->size()));
            for (const toml::node &e : *a) {
                const double x = as_number(e, def, where);
                check_range(x, def, where);
                v.reals.push_back(x);
            }
            break;
        }
        }
        return v;
    }

    static std::string unknown_key(const std::string &path) {
        const std::string near = did_you_mean(path);
        return near.empty() ? "unknown key (see `aedem keys`)"
                            : fmt::format("unknown key; did you mean '{}'? (see `aedem keys`)", near);
    }

    void walk(const toml::table &t, const std::string &prefix) {
        for (auto &&[key, node] : t) {
            const std::string path = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
            const std::string where = where_of(cfg.path_, key.source());
            if (node.is_table()) {
                if (!is_section(path))
                    error(where, path, "unknown section (see `aedem keys`)");
                walk(*node.as_table(), path);
                continue;
            }
            const KeyDef *def = find_key(path);
            if (!def)
                error(where, path, is_section(path) ? "is a section, not a key" : unknown_key(path));
            cfg.values_[path] = convert(node, *def, where_of(cfg.path_, node.source()));
        }
    }

    void apply_override(const std::string &assignment) {
        const auto eq = assignment.find('=');
        const std::string where = fmt::format("--set '{}'", assignment);
        if (eq == std::string::npos || eq == 0)
            error(where, assignment, "expected --set key=value");
        const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
        const KeyDef *def = find_key(key);
        if (!def)
            error(where, key, unknown_key(key));
        toml::table parsed;
        try {
            parsed = toml::parse(std::string_view(fmt::format("v = {}", value)), std::string_view("--set"));
        } catch (const toml::parse_error &) {
            if (def->type != KeyType::string)
                error(where, key, fmt::format("cannot read '{}' as {}", value, type_name(def->type)));
            parsed = toml::table{{"v", value}}; // a bare word for a string key
        }
        ConfigValue v = convert(*parsed.get("v"), *def, where);
        cfg.values_[key] = v;
    }

    void fill_defaults() {
        for (const KeyDef &def : case_schema()) {
            if (cfg.values_.count(def.path))
                continue;
            toml::table parsed =
                toml::parse(std::string_view(fmt::format("v = {}", def.default_toml)), std::string_view("default"));
            ConfigValue v = convert(*parsed.get("v"), def, "default");
            v.given = false;
            cfg.values_[def.path] = v;
        }
    }
};

CaseConfig CaseConfig::load(const std::string &path, const std::vector<std::string> &overrides) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (fs::is_directory(st))
        throw CaseError(fmt::format("{}: is a folder, not a case file (give the .toml inside it)", path));
    if (fs::exists(st) && !fs::is_regular_file(st))
        throw CaseError(fmt::format("{}: not a regular file (a case is a TOML text file)", path));
    // a case is a few kilobytes of text; anything far larger is not one
    constexpr std::uintmax_t largest = 16u << 20;
    if (fs::is_regular_file(st) && fs::file_size(path, ec) > largest)
        throw CaseError(fmt::format("{}: {} bytes, larger than any case file can be (16 MiB); particle and bond "
                                    "tables belong in CSV files the case names",
                                    path, fs::file_size(path, ec)));
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw CaseError(fmt::format("{}: cannot open the case file", path));
    std::stringstream buf;
    buf << in.rdbuf();
    return parse(buf.str(), path, overrides);
}

CaseConfig CaseConfig::parse(const std::string &text, const std::string &path,
                             const std::vector<std::string> &overrides) {
    CaseConfig cfg;
    cfg.path_ = path;
    cfg.case_text_ = text;
    toml::table root;
    try {
        root = toml::parse(cfg.case_text_, path);
    } catch (const toml::parse_error &e) {
        throw CaseError(fmt::format("{}:{}:{}: syntax error: {}", path, e.source().begin.line, e.source().begin.column,
                                    e.description()));
    }
    cfg.sets_nothing_ = root.empty() && overrides.empty();
    CaseLoader loader{cfg};
    loader.walk(root, "");
    for (const std::string &o : overrides)
        loader.apply_override(o);
    loader.fill_defaults();
    cfg.name_ = cfg.text("case.name");
    // the name becomes the folder out/<name>: one plain path component
    if (!cfg.name_.empty()) {
        const bool plain = cfg.name_ != "." && cfg.name_ != ".." &&
                           std::all_of(cfg.name_.begin(), cfg.name_.end(), [](unsigned char ch) {
                               return std::isalnum(ch) || ch == '_' || ch == '-' || ch == '.';
                           });
        if (!plain)
            cfg.fail("case.name", fmt::format("'{}' is not a plain name (letters, digits, '_', '-', '.'): it "
                                              "names the output folder out/<name>",
                                              cfg.name_));
    }
    // the file's stem; a case given as text under a label ("<dict>", a script's) is "case"
    if (cfg.name_.empty())
        cfg.name_ = !path.empty() && path[0] == '<' ? "case" : std::filesystem::path(path).stem().string();
    return cfg;
}

const ConfigValue &CaseConfig::get(const std::string &key, KeyType type) const {
    auto it = values_.find(key);
    if (it == values_.end() || it->second.type != type)
        throw std::logic_error("case key not in the table or of another type: " + key);
    read_.insert(key);
    return it->second;
}

double CaseConfig::real(const std::string &k) const {
    return get(k, KeyType::real).real;
}
std::int64_t CaseConfig::integer(const std::string &k) const {
    return get(k, KeyType::integer).integer;
}
bool CaseConfig::boolean(const std::string &k) const {
    return get(k, KeyType::boolean).boolean;
}
const std::string &CaseConfig::text(const std::string &k) const {
    return get(k, KeyType::string).text;
}
const std::vector<double> &CaseConfig::reals(const std::string &k) const {
    return get(k, KeyType::real_array).reals;
}
bool CaseConfig::given(const std::string &k) const {
    auto it = values_.find(k);
    return it != values_.end() && it->second.given;
}

std::string CaseConfig::locate(const std::string &key) const {
    auto it = values_.find(key);
    const std::string where = it == values_.end() ? path_ : it->second.where;
    return fmt::format("{}: key '{}'", where == "default" ? path_ + " (default value)" : where, key);
}

void CaseConfig::fail(const std::string &key, const std::string &message) const {
    throw CaseError(fmt::format("{}: {}", locate(key), message));
}

std::string CaseConfig::resolve_path(const std::string &relative) const {
    std::filesystem::path p(relative);
    if (p.is_absolute())
        return p.string();
    return (std::filesystem::path(path_).parent_path() / p).lexically_normal().string();
}

std::vector<std::string> CaseConfig::unread_keys() const {
    std::vector<std::string> out;
    for (const KeyDef &def : case_schema())
        if (!read_.count(def.path))
            out.push_back(def.path);
    return out;
}

std::string CaseConfig::resolved_toml() const {
    // sections in order of first appearance in the key table, each written once
    std::vector<std::string> sections;
    for (const KeyDef &def : case_schema()) {
        const std::string sec = def.path.substr(0, def.path.find('.'));
        if (std::find(sections.begin(), sections.end(), sec) == sections.end())
            sections.push_back(sec);
    }
    std::string out;
    for (const std::string &sec : sections) {
        out += fmt::format("{}[{}]\n", out.empty() ? "" : "\n", sec);
        for (const KeyDef &def : case_schema()) {
            const auto dot = def.path.find('.');
            if (def.path.substr(0, dot) != sec)
                continue;
            const std::string key = def.path.substr(dot + 1);
            const ConfigValue &v = values_.at(def.path);
            std::string lit;
            if (def.path == "case.name") {
                out += fmt::format("name = {}\n", quote(name_));
                continue;
            }
            switch (def.type) {
            case KeyType::real:
                lit = format_real(v.real);
                break;
            case KeyType::integer:
                lit = std::to_string(v.integer);
                break;
            case KeyType::boolean:
                lit = v.boolean ? "true" : "false";
                break;
            case KeyType::string:
                lit = quote(v.text);
                break;
            case KeyType::real_array:
                lit = "[";
                for (std::size_t i = 0; i < v.reals.size(); ++i)
                    lit += fmt::format("{}{}", i ? ", " : "", format_real(v.reals[i]));
                lit += "]";
                break;
            }
            out += fmt::format("{} = {}{}\n", key, lit,
                               def.unit.empty() || def.unit == "1" ? std::string() : fmt::format("  # {}", def.unit));
        }
    }
    return out;
}

} // namespace aedem
