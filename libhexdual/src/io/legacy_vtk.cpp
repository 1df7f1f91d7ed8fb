// Legacy .vtk reading, our own: VTK 9.2's reader overruns buffers and crashes on damaged files
// (inconsistent CELLS sizes, corrupted binary data), so every count here is checked against the
// bytes that remain before anything is allocated or read. It reads UNSTRUCTURED_GRID files in
// ASCII or BINARY (big-endian), with cells as version 5.x OFFSETS/CONNECTIVITY arrays or as the
// older "CELLS n size" lists, CELL_TYPES, and cell data as SCALARS or FIELD arrays (block ids
// from "block" or "CellEntityIds", as Gmsh writes them); names come from the FieldData string
// arrays "BlockNames" and "SurfaceNames". Other attributes are skipped by their declared size.
// Writing stays with VTK's writer.
#include "formats.hpp"

#include <cctype>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <string_view>

namespace hexdual::io::detail {

namespace {

class Parser {
public:
    Parser(std::string_view bytes, bool binary) : s_(bytes), binary_(binary) {}

    bool at_end() {
        skip_space();
        return pos_ >= s_.size();
    }
    // The next whitespace-separated word (empty at the end).
    std::string word() {
        skip_space();
        const std::size_t start = pos_;
        while (pos_ < s_.size() && !is_space(s_[pos_]))
            ++pos_;
        return std::string(s_.substr(start, pos_ - start));
    }
    long long integer(const char* what) {
        const std::string w = word();
        try {
            std::size_t used = 0;
            const long long v = std::stoll(w, &used);
            if (used == w.size())
                return v;
        } catch (const std::exception&) {
        }
        throw InputError(std::string("expected a number for ") + what + ", found '" +
                         w.substr(0, 32) + "'");
    }
    std::size_t count(const char* what) {
        const long long v = integer(what);
        // Every item takes at least one byte of the file (binary) or two (ASCII).
        if (v < 0 || static_cast<unsigned long long>(v) > s_.size())
            throw InputError(std::string("the ") + what + " count " + std::to_string(v) +
                             " cannot fit in a file of " + std::to_string(s_.size()) + " bytes");
        return static_cast<std::size_t>(v);
    }
    std::string line() {
        const std::size_t start = pos_;
        while (pos_ < s_.size() && s_[pos_] != '\n')
            ++pos_;
        std::string r(s_.substr(start, pos_ - start));
        if (pos_ < s_.size())
            ++pos_;
        if (!r.empty() && r.back() == '\r')
            r.pop_back();
        return r;
    }

    // n values of a VTK data type, as doubles (exact for the integers and doubles meshes hold).
    std::vector<double> values(std::size_t n, const std::string& type) {
        std::vector<double> r;
        if (!binary_) {
            if (n > s_.size() - pos_)
                throw InputError("the file ends before its " + std::to_string(n) + " values");
            r.reserve(n);
            for (std::size_t i = 0; i < n; ++i) {
                const std::string w = word();
                try {
                    std::size_t used = 0;
                    r.push_back(std::stod(w, &used));
                    if (used != w.size())
                        throw std::invalid_argument(w);
                } catch (const std::exception&) {
                    throw InputError("bad value '" + w.substr(0, 32) + "' in a data section");
                }
            }
            return r;
        }
        const std::size_t w = width(type);
        if (w == 0)
            throw InputError("unsupported data type '" + type + "'");
        binary_start();
        if (n > (s_.size() - pos_) / w)
            throw InputError("the file ends inside a binary block of " + std::to_string(n) +
                             " values (truncated?)");
        r.resize(n);
        for (std::size_t i = 0; i < n; ++i)
            r[i] = big_endian(s_.data() + pos_ + i * w, type);
        pos_ += n * w;
        return r;
    }

    // n strings of a FIELD array.
    std::vector<std::string> strings(std::size_t n) {
        std::vector<std::string> r;
        if (!binary_) {
            line(); // the rest of the array's header line
            for (std::size_t i = 0; i < n && pos_ < s_.size(); ++i)
                r.push_back(percent_decode(line()));
            return r;
        }
        binary_start();
        for (std::size_t i = 0; i < n; ++i) {
            if (pos_ >= s_.size())
                throw InputError("the file ends inside a string array");
            const auto b = static_cast<unsigned char>(s_[pos_]);
            std::size_t len = 0, head = 0;
            switch (b >> 6) {
            case 3:
                len = b & 0x3f, head = 1;
                break;
            case 2:
                len = ((b & 0x3f) << 8) | byte(pos_ + 1), head = 2;
                break;
            default: {
                head = (b >> 6) == 1 ? 4 : 8;
                len = b & 0x3f;
                for (std::size_t k = 1; k < head; ++k)
                    len = (len << 8) | byte(pos_ + k);
            }
            }
            if (head > s_.size() - pos_ || len > s_.size() - pos_ - head)
                throw InputError("a string of the file runs past its end");
            r.emplace_back(s_.substr(pos_ + head, len));
            pos_ += head + len;
        }
        return r;
    }

private:
    std::string_view s_;
    bool binary_;
    std::size_t pos_ = 0;

    static bool is_space(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }
    void skip_space() {
        while (pos_ < s_.size() && is_space(s_[pos_]))
            ++pos_;
    }
    std::size_t byte(std::size_t at) const {
        if (at >= s_.size())
            throw InputError("the file ends inside a string header");
        return static_cast<unsigned char>(s_[at]);
    }
    // Binary data starts right after the newline ending the section's header line.
    void binary_start() {
        while (pos_ < s_.size() && s_[pos_] != '\n')
            ++pos_;
        if (pos_ < s_.size())
            ++pos_;
    }
    static std::size_t width(const std::string& t) {
        if (t == "bit" || t == "unsigned_char" || t == "char")
            return t == "bit" ? 0 : 1;
        if (t == "short" || t == "unsigned_short")
            return 2;
        if (t == "int" || t == "unsigned_int" || t == "float")
            return 4;
        if (t == "long" || t == "unsigned_long" || t == "double" || t == "vtktypeint64" ||
            t == "vtktypeuint64" || t == "vtkIdType")
            return 8;
        return 0;
    }
    static double big_endian(const char* p, const std::string& t) {
        const std::size_t w = width(t);
        unsigned char b[8];
        for (std::size_t i = 0; i < w; ++i)
            b[i] = static_cast<unsigned char>(p[w - 1 - i]);
        auto as = [&](auto v) {
            std::memcpy(&v, b, sizeof(v));
            return static_cast<double>(v);
        };
        if (t == "unsigned_char")
            return as(std::uint8_t{});
        if (t == "char")
            return as(std::int8_t{});
        if (t == "short")
            return as(std::int16_t{});
        if (t == "unsigned_short")
            return as(std::uint16_t{});
        if (t == "int")
            return as(std::int32_t{});
        if (t == "unsigned_int")
            return as(std::uint32_t{});
        if (t == "float")
            return as(float{});
        if (t == "double")
            return as(double{});
        if (t == "vtktypeuint64" || t == "unsigned_long")
            return as(std::uint64_t{});
        return as(std::int64_t{});
    }
    static std::string percent_decode(const std::string& s) {
        std::string r;
        for (std::size_t i = 0; i < s.size(); ++i) {
            if (s[i] == '%' && i + 2 < s.size() &&
                std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
                std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
                r += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
                i += 2;
            } else {
                r += s[i];
            }
        }
        return r;
    }
};

void parse_names(const std::vector<std::string>& values, std::map<std::int32_t, std::string>& out) {
    for (const auto& v : values)
        if (const auto colon = v.find(':'); colon != std::string::npos) {
            try {
                out[std::stoi(v.substr(0, colon))] = v.substr(colon + 1);
            } catch (const std::exception&) {
            }
        }
}

// Items per tuple of the fixed-size attributes, to skip them.
std::size_t attribute_width(const std::string& kw) {
    if (kw == "VECTORS" || kw == "NORMALS")
        return 3;
    if (kw == "TENSORS")
        return 9;
    return 0;
}

} // namespace

namespace {

// An index, offset or cell type read as a number: refused if it is not an integer that fits.
long long integral(double x, const std::string& where) {
    if (!(x >= -9.0e18 && x <= 9.0e18) || x != static_cast<double>(static_cast<long long>(x)))
        throw InputError(where + " holds " + std::to_string(x) + ", which is not an integer");
    return static_cast<long long>(x);
}
long long integral(double x, std::size_t cell) {
    return integral(x, "cell " + std::to_string(cell) + " of CELLS");
}
std::vector<long long> integers(const std::vector<double>& xs, const std::string& where) {
    std::vector<long long> out;
    out.reserve(xs.size());
    for (double x : xs)
        out.push_back(integral(x, where));
    return out;
}

} // namespace

HexMesh read_legacy_vtk(const std::filesystem::path& file, ReadReport& report) {
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    Parser head(bytes, false);
    const std::string version = head.line();
    if (version.rfind("# vtk DataFile Version", 0) != 0)
        throw InputError("not a legacy VTK file (no '# vtk DataFile Version' line)");
    const bool v5 = std::atof(version.c_str() + 22) >= 5.0;
    head.line(); // title
    const std::string encoding = head.line();
    const bool binary = encoding.rfind("BINARY", 0) == 0;
    if (!binary && encoding.rfind("ASCII", 0) != 0)
        throw InputError("the third line must say ASCII or BINARY");
    Parser p(bytes, binary); // again from the start, now knowing how data is encoded
    p.line(), p.line(), p.line();
    if (p.word() != "DATASET" || p.word() != "UNSTRUCTURED_GRID")
        throw InputError("the legacy VTK file holds no UNSTRUCTURED_GRID");

    HexMesh mesh;
    std::vector<long long> offsets, conn, types;
    std::vector<double> block, entity;
    std::size_t cell_data_n = 0;
    bool in_cell_data = false;
    while (!p.at_end()) {
        const std::string kw = p.word();
        if (kw == "FIELD") {
            p.word(); // the field's name
            const std::size_t arrays = p.count("FIELD arrays");
            for (std::size_t a = 0; a < arrays; ++a) {
                const std::string name = p.word();
                const std::size_t comps = p.count("components");
                const std::size_t tuples = p.count("tuples");
                const std::string type = p.word();
                if (comps > 0 && tuples > bytes.size() / comps)
                    throw InputError("array " + name + " declares more values than the file holds");
                if (type == "string") {
                    const auto v = p.strings(comps * tuples);
                    if (name == "BlockNames")
                        parse_names(v, mesh.block_names);
                    else if (name == "SurfaceNames")
                        parse_names(v, mesh.surface_names);
                } else {
                    auto v = p.values(comps * tuples, type);
                    if (in_cell_data && comps == 1 && tuples == cell_data_n) {
                        if (name == "block")
                            block = std::move(v);
                        else if (name == "CellEntityIds")
                            entity = std::move(v);
                    }
                }
            }
        } else if (kw == "POINTS") {
            const std::size_t n = p.count("POINTS");
            const auto xyz = p.values(3 * n, p.word());
            mesh.points.resize(n);
            for (std::size_t i = 0; i < n; ++i)
                mesh.points[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
        } else if (kw == "CELLS") {
            const std::size_t a = p.count("CELLS"), b = p.count("CELLS size");
            if (v5) {
                if (p.word() != "OFFSETS")
                    throw InputError("CELLS must be followed by OFFSETS in a version 5 file");
                const auto o = p.values(a, p.word());
                if (p.word() != "CONNECTIVITY")
                    throw InputError("OFFSETS must be followed by CONNECTIVITY");
                const auto c = p.values(b, p.word());
                offsets = integers(o, "OFFSETS");
                conn = integers(c, "CONNECTIVITY");
            } else {
                const auto list = p.values(b, "int");
                offsets.push_back(0);
                std::size_t at = 0;
                for (std::size_t cell = 0; cell < a; ++cell) {
                    if (at >= list.size())
                        throw InputError("CELLS declares " + std::to_string(a) + " cells in " +
                                         std::to_string(b) + " integers, but they do not fit");
                    const auto k = integral(list[at], cell);
                    if (k < 0 || static_cast<std::size_t>(k) > list.size() - at - 1)
                        throw InputError("cell " + std::to_string(cell) + " of CELLS runs past " +
                                         "the declared size");
                    for (long long i = 0; i < k; ++i)
                        conn.push_back(integral(list[at + 1 + static_cast<std::size_t>(i)], cell));
                    at += static_cast<std::size_t>(k) + 1;
                    offsets.push_back(static_cast<long long>(conn.size()));
                }
                if (at != list.size())
                    throw InputError("CELLS declares " + std::to_string(b) + " integers but its " +
                                     std::to_string(a) + " cells hold " + std::to_string(at) +
                                     "; fix the CELLS header");
            }
        } else if (kw == "CELL_TYPES") {
            const auto t = p.values(p.count("CELL_TYPES"), "int");
            types = integers(t, "CELL_TYPES");
        } else if (kw == "CELL_DATA" || kw == "POINT_DATA") {
            in_cell_data = kw == "CELL_DATA";
            cell_data_n = p.count(kw.c_str());
        } else if (kw == "SCALARS") {
            const std::string name = p.word(), type = p.word();
            std::string next = p.word();
            std::size_t comps = 1;
            if (next != "LOOKUP_TABLE") {
                comps = static_cast<std::size_t>(std::max(1LL, std::atoll(next.c_str())));
                next = p.word();
            }
            if (next != "LOOKUP_TABLE")
                throw InputError("SCALARS " + name + " has no LOOKUP_TABLE line");
            p.word(); // the table's name
            if (comps > 4)
                throw InputError("SCALARS " + name + " declares " + std::to_string(comps) +
                                 " components");
            auto v = p.values(cell_data_n * comps, type);
            if (in_cell_data && comps == 1) {
                if (name == "block")
                    block = std::move(v);
                else if (name == "CellEntityIds")
                    entity = std::move(v);
            }
        } else if (const std::size_t w = attribute_width(kw); w > 0) {
            p.word();
            p.values(cell_data_n * w, p.word());
        } else if (kw == "METADATA") {
            // INFORMATION / COMPONENT_NAMES blocks, ended by an empty line.
            p.line();
            while (!p.at_end()) {
                const std::string l = p.line();
                if (l.empty())
                    break;
            }
        } else {
            throw InputError("unsupported legacy VTK section '" + kw.substr(0, 32) + "'");
        }
    }

    const std::size_t nc = types.size();
    if (offsets.size() != nc + 1 || offsets.front() != 0 ||
        offsets.back() != static_cast<long long>(conn.size()))
        throw InputError("CELLS and CELL_TYPES do not describe the same cells");
    if ((!block.empty() && block.size() != nc) || (!entity.empty() && entity.size() != nc))
        throw InputError("a cell data array does not hold one value per cell");
    const std::vector<double>& block_ids = block.empty() ? entity : block;
    std::map<int, long long> unsupported, skipped;
    const auto np = static_cast<long long>(mesh.points.size());
    for (std::size_t c = 0; c < nc; ++c) {
        const long long first = offsets[c], n = offsets[c + 1] - first;
        if (n < 0 || first < 0 || offsets[c + 1] > static_cast<long long>(conn.size()))
            throw InputError("cell " + std::to_string(c) + " has inconsistent offsets");
        auto id = [&](long long k) {
            const long long v = conn[static_cast<std::size_t>(first + k)];
            if (v < 0 || v >= np)
                throw InputError("cell " + std::to_string(c) + " refers to point " +
                                 std::to_string(v) + " of " + std::to_string(np));
            return static_cast<Index>(v);
        };
        const auto type = static_cast<int>(types[c]);
        const int quadratic = vtk_quadratic_hex_nodes(type);
        if (((type == 12 || type == 11) && n == 8) || (quadratic > 0 && n == quadratic)) {
            Hex h;
            for (int k = 0; k < 8; ++k)
                h[k] = id(k);
            if (type == 11)
                h = {h[0], h[1], h[3], h[2], h[4], h[5], h[7], h[6]};
            mesh.add_hex(h, block_ids.empty() ? 1 : static_cast<std::int32_t>(block_ids[c]));
            if (quadratic > 0) {
                ++report.quadratic_hexes[vtk_cell_name(type)];
                std::array<Index, 12> mids;
                for (int i = 0; i < 12; ++i)
                    mids[i] = id(8 + i);
                note_curved_edges(report, mesh.points, h, mids, vtk_hex20_edges);
            }
        } else if ((type == 9 && n == 4) ||
                   (vtk_quadratic_quad_nodes(type) > 0 && n == vtk_quadratic_quad_nodes(type))) {
            mesh.surface_quads.push_back(
                {{id(0), id(1), id(2), id(3)},
                 entity.empty() ? 1 : static_cast<std::int32_t>(entity[c])});
        } else if (vtk_cell_dimension(type) == 3) {
            ++unsupported[type];
        } else {
            ++skipped[type];
        }
    }
    tally_vtk_cells(unsupported, skipped, report);
    return mesh;
}

} // namespace hexdual::io::detail
