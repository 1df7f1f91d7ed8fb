// .msh reading, our own: MSH 2.2 and 4.1, ASCII or binary (little-endian), as Gmsh writes them.
// Gmsh's reader (4.8) trusts a damaged file: flipped bytes in a binary .msh crashed it (a node
// tag far past the others) or kept it busy for minutes, and after one file it could not read it
// read every later one as empty. Here every count is checked against the bytes that remain
// before anything is sized by it, and every element's nodes against those the file defines.
// What it makes is what reading through the Gmsh API made: every node, in the order of its tags;
// the linear hexes of the volume entities, in the order of their tags, each in the block of its
// entity's first physical group (else of the entity); the quads of the surface entities, entity
// by entity, each on its entity's first physical surface (else the entity); the groups' names.
// Writing stays with Gmsh (gmsh_io.cpp), which is loaded only for that.
#include "formats.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <string_view>
#include <unordered_set>

namespace hexdual::io::detail {

namespace {

constexpr int msh_quad4 = 3, msh_hex8 = 5;
// Quadratic hexes and quads, their corner nodes first as in the linear ones.
constexpr int msh_hex20 = 17, msh_hex27 = 12, msh_quad8 = 16, msh_quad9 = 10;

struct ElementType {
    int dim, nodes;
    const char* name; // as Gmsh's getElementProperties names it
};

// Gmsh's element types up to fifth order (its numbering).
std::optional<ElementType> element_type(long long t) {
    switch (t) {
    case 1:
        return ElementType{1, 2, "Line 2"};
    case 2:
        return ElementType{2, 3, "Triangle 3"};
    case 3:
        return ElementType{2, 4, "Quadrilateral 4"};
    case 4:
        return ElementType{3, 4, "Tetrahedron 4"};
    case 5:
        return ElementType{3, 8, "Hexahedron 8"};
    case 6:
        return ElementType{3, 6, "Prism 6"};
    case 7:
        return ElementType{3, 5, "Pyramid 5"};
    case 8:
        return ElementType{1, 3, "Line 3"};
    case 9:
        return ElementType{2, 6, "Triangle 6"};
    case 10:
        return ElementType{2, 9, "Quadrilateral 9"};
    case 11:
        return ElementType{3, 10, "Tetrahedron 10"};
    case 12:
        return ElementType{3, 27, "Hexahedron 27"};
    case 13:
        return ElementType{3, 18, "Prism 18"};
    case 14:
        return ElementType{3, 14, "Pyramid 14"};
    case 15:
        return ElementType{0, 1, "Point"};
    case 16:
        return ElementType{2, 8, "Quadrilateral 8"};
    case 17:
        return ElementType{3, 20, "Hexahedron 20"};
    case 18:
        return ElementType{3, 15, "Prism 15"};
    case 19:
        return ElementType{3, 13, "Pyramid 13"};
    case 20:
        return ElementType{2, 9, "Triangle 9"};
    case 21:
        return ElementType{2, 10, "Triangle 10"};
    case 22:
        return ElementType{2, 12, "Triangle 12"};
    case 23:
        return ElementType{2, 15, "Triangle 15"};
    case 24:
        return ElementType{2, 15, "Triangle 15"};
    case 25:
        return ElementType{2, 21, "Triangle 21"};
    case 26:
        return ElementType{1, 4, "Line 4"};
    case 27:
        return ElementType{1, 5, "Line 5"};
    case 28:
        return ElementType{1, 6, "Line 6"};
    case 29:
        return ElementType{3, 20, "Tetrahedron 20"};
    case 30:
        return ElementType{3, 35, "Tetrahedron 35"};
    case 31:
        return ElementType{3, 56, "Tetrahedron 56"};
    case 92:
        return ElementType{3, 64, "Hexahedron 64"};
    case 93:
        return ElementType{3, 125, "Hexahedron 125"};
    default:
        return std::nullopt;
    }
}

ElementType known_type(long long t) {
    if (auto e = element_type(t))
        return *e;
    throw InputError("element type " + std::to_string(t) +
                     " is not one hexmatch knows (Gmsh's types 1-31, 92 and 93)");
}

// Up to 32 bytes of the file for a message, each one that is not printable ASCII as '?'.
std::string shown(std::string_view w) {
    std::string r(w.substr(0, 32));
    for (char& c : r)
        if (c < 0x20 || c > 0x7e)
            c = '?';
    return r;
}

// The file's bytes, read from the front: words and lines of the ASCII parts, values of the
// binary ones, each checked against what is left.
class Reader {
public:
    explicit Reader(std::string_view s) : s_(s) {}

    std::size_t left() const { return s_.size() - pos_; }
    bool at_end() {
        skip_space();
        return pos_ >= s_.size();
    }
    std::string_view word() {
        skip_space();
        const std::size_t start = pos_;
        while (pos_ < s_.size() && !is_space(s_[pos_]))
            ++pos_;
        return s_.substr(start, pos_ - start);
    }
    template <class T>
    T number(const char* what) {
        const std::string_view w = word();
        T v{};
        const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
        if (ec != std::errc() || end != w.data() + w.size())
            throw InputError(std::string("expected ") + what + ", found '" + shown(w) + "'");
        return v;
    }
    // A count of entries that each take at least `bytes` of the file.
    std::size_t count(unsigned long long n, std::size_t bytes, const char* what,
                      const char* noun = "entries") const {
        if (n > left() / bytes)
            throw InputError(std::string(what) + " declares " + std::to_string(n) + " " + noun +
                             ", more than the " + std::to_string(left()) +
                             " bytes left in the file can hold (a corrupt or hostile header)");
        return static_cast<std::size_t>(n);
    }
    std::string_view line() {
        const std::size_t start = pos_;
        while (pos_ < s_.size() && s_[pos_] != '\n')
            ++pos_;
        std::string_view r = s_.substr(start, pos_ - start);
        if (pos_ < s_.size())
            ++pos_;
        if (!r.empty() && r.back() == '\r')
            r.remove_suffix(1);
        return r;
    }
    // Binary values start after the newline that ends the ASCII line before them.
    void to_next_line() { line(); }
    template <class T>
    T binary(const char* what) {
        if (left() < sizeof(T))
            throw InputError(std::string("the file ends inside ") + what + " (truncated?)");
        T v;
        std::memcpy(&v, s_.data() + pos_, sizeof(T));
        pos_ += sizeof(T);
        return v;
    }
    // A value in the file's encoding: binary, or an ASCII word.
    template <class T>
    T value(bool binary_file, const char* what) {
        return binary_file ? binary<T>(what) : number<T>(what);
    }
    // "$End<name>" next (after whitespace), or the section's counts and its data disagree.
    void end_of(std::string_view name) {
        const std::string_view w = word();
        if (w.size() != name.size() + 4 || w.substr(0, 4) != "$End" || w.substr(4) != name)
            throw InputError("$" + std::string(name) +
                             " does not end where its counts say (found '" + shown(w) +
                             "' instead of $End" + std::string(name) + ")");
    }
    // Past "$End<name>", for the sections not read.
    void skip_section(std::string_view name) {
        const std::string end = "$End" + std::string(name);
        const std::size_t at = s_.find(end, pos_);
        if (at == std::string_view::npos)
            throw InputError("section $" + shown(name) + " has no $End" + shown(name));
        pos_ = at + end.size();
    }

private:
    static bool is_space(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }
    void skip_space() {
        while (pos_ < s_.size() && is_space(s_[pos_]))
            ++pos_;
    }
    std::string_view s_;
    std::size_t pos_ = 0;
};

struct RawElement {
    unsigned long long tag;
    std::array<unsigned long long, 8> nodes; // (the first 4 of a quad)
    std::size_t mids = none;                 // a quadratic hex's: Model::mid_tags[mids]
    static constexpr std::size_t none = ~std::size_t{0};
};

// What the sections hold, before the node tags are turned into indices.
struct Model {
    double version = 0;
    bool binary = false;
    std::map<std::pair<int, int>, std::string> names;         // (dim, physical tag)
    std::map<std::pair<int, int>, std::vector<int>> groups;   // (dim, entity): physical tags
    std::vector<std::pair<unsigned long long, Vec3>> nodes;   // tag, position
    std::map<int, std::vector<RawElement>> hexes, quads;      // by volume / surface entity
    std::map<std::string, long long> unsupported;             // volume cells, by name
    std::map<std::string, long long> quadratic;               // hexes taken on their corners
    std::vector<std::array<unsigned long long, 12>> mid_tags; // their mid-edge nodes' tags
    std::map<std::pair<int, long long>, long long> skipped;   // (surface, type): count
    std::map<int, int> volumes, surfaces;                     // entities seen: tag -> 1
};

// A size_t of MSH 4.1: 8 bytes in a binary file, a word in an ASCII one.
unsigned long long size_41(Reader& r, const Model& m, const char* what) {
    return r.value<std::uint64_t>(m.binary, what);
}

// What opens a 4.1 $Nodes or $Elements: the number of entity blocks and of entries, checked
// against the bytes left, then the smallest and largest tag (not needed).
std::pair<std::size_t, std::size_t> counts_41(Reader& r, const Model& m, const char* section) {
    const std::size_t blocks =
        r.count(size_41(r, m, "a block count"), 16, section, "entity blocks");
    const std::size_t total = r.count(size_41(r, m, "an entry count"), 8, section);
    size_41(r, m, "the smallest tag");
    size_41(r, m, "the largest tag");
    return {blocks, total};
}

void read_format(Reader& r, Model& m) {
    const double version = r.number<double>("the MSH version");
    // (2.0 and 2.1 are laid out as 2.2.)
    m.version = version >= 2 && version < 2.3 ? 2.2 : version;
    const int type = r.number<int>("the file type (0 ASCII, 1 binary)");
    const int size = r.number<int>("the data size");
    if (m.version != 2.2 && m.version != 4.1)
        throw InputError("MSH version " + std::to_string(version).substr(0, 6) +
                         " is not read (2.2 and 4.1 are); save the mesh again with Gmsh as "
                         "version 4.1 or 2.2");
    if (type != 0 && type != 1)
        throw InputError("the MSH file type is " + std::to_string(type) + ", not 0 or 1");
    if (size != 8)
        throw InputError("the MSH data size is " + std::to_string(size) + ", not 8");
    m.binary = type == 1;
    if (m.binary) {
        r.to_next_line();
        if (r.binary<int>("the byte-order mark") != 1)
            throw InputError("the binary .msh is big-endian, which is not read; save it again "
                             "on a little-endian machine, or as ASCII");
    }
    r.end_of("MeshFormat");
}

void read_names(Reader& r, Model& m) {
    const std::size_t n =
        r.count(r.number<unsigned long long>("the number of names"), 6, "$PhysicalNames");
    for (std::size_t i = 0; i < n; ++i) {
        const int dim = r.number<int>("a physical name's dimension");
        const int tag = r.number<int>("a physical name's tag");
        std::string_view rest = r.line();
        const std::size_t a = rest.find('"'), b = rest.rfind('"');
        if (a == std::string_view::npos || b == a)
            throw InputError("a physical name is not in quotes: '" + shown(rest) + "'");
        m.names[{dim, tag}] = std::string(rest.substr(a + 1, b - a - 1));
    }
    r.end_of("PhysicalNames");
}

// 4.1 only: the entities and their physical groups.
void read_entities(Reader& r, Model& m) {
    std::array<std::size_t, 4> n{};
    for (std::size_t& k : n)
        k = r.count(r.value<std::uint64_t>(m.binary, "an entity count"), 8, "$Entities");
    for (int dim = 0; dim < 4; ++dim)
        for (std::size_t i = 0; i < n[dim]; ++i) {
            const int tag = r.value<int>(m.binary, "an entity tag");
            for (int k = 0; k < (dim == 0 ? 3 : 6); ++k)
                r.value<double>(m.binary, "a bound");
            const std::size_t np = r.count(r.value<std::uint64_t>(m.binary, "a physical tag count"),
                                           m.binary ? 4 : 2, "an entity's physical tags");
            auto& g = m.groups[{dim, tag}];
            for (std::size_t p = 0; p < np; ++p)
                g.push_back(r.value<int>(m.binary, "a physical tag"));
            if (dim > 0) {
                const std::size_t nb =
                    r.count(r.value<std::uint64_t>(m.binary, "a bounding entity count"),
                            m.binary ? 4 : 2, "an entity's bounding entities");
                for (std::size_t b = 0; b < nb; ++b)
                    r.value<int>(m.binary, "a bounding entity");
            }
            if (dim == 3)
                m.volumes[tag] = 1;
            if (dim == 2)
                m.surfaces[tag] = 1;
        }
    r.end_of("Entities");
}

// $Nodes, or in 2.2 $ParametricNodes (each node followed by the dimension and tag of the entity
// it lies on, and its 0, 1 or 2 parametric coordinates on it).
void read_nodes(Reader& r, Model& m, bool parametric = false) {
    const char* section = parametric ? "ParametricNodes" : "Nodes";
    if (m.version == 2.2) {
        const std::size_t n = r.count(r.number<unsigned long long>("the number of nodes"),
                                      m.binary ? 28 : 8, section);
        m.nodes.reserve(n);
        if (m.binary)
            r.to_next_line();
        for (std::size_t i = 0; i < n; ++i) {
            unsigned long long tag = 0;
            if (m.binary) {
                const int t = r.binary<int>("a node tag");
                if (t <= 0)
                    throw InputError("node tag " + std::to_string(t) + " is not positive");
                tag = static_cast<unsigned long long>(t);
            } else {
                tag = r.number<unsigned long long>("a node tag");
            }
            const double x = r.value<double>(m.binary, "a coordinate"),
                         y = r.value<double>(m.binary, "a coordinate"),
                         z = r.value<double>(m.binary, "a coordinate");
            m.nodes.push_back({tag, {x, y, z}});
            if (parametric) {
                const int dim = r.value<int>(m.binary, "a node's dim");
                r.value<int>(m.binary, "a node's entity");
                for (int k = 0; k < (dim == 1 || dim == 2 ? dim : 0); ++k)
                    r.value<double>(m.binary, "a parametric coordinate");
            }
        }
        r.end_of(section);
        return;
    }
    auto size = [&](const char* what) { return size_41(r, m, what); };
    const auto [blocks, total] = counts_41(r, m, "$Nodes");
    m.nodes.reserve(total);
    for (std::size_t b = 0; b < blocks; ++b) {
        const int dim = r.value<int>(m.binary, "a block's dim");
        r.value<int>(m.binary, "a block's entity");
        const int with_uvw = r.value<int>(m.binary, "a block's parametric flag");
        const std::size_t n = r.count(size("a block's node count"), 8, "a $Nodes block");
        if (m.nodes.size() + n > total)
            throw InputError("$Nodes holds more nodes than the " + std::to_string(total) +
                             " it declares");
        const int extra = with_uvw ? std::clamp(dim, 0, 3) : 0;
        const std::size_t first = m.nodes.size();
        for (std::size_t i = 0; i < n; ++i)
            m.nodes.push_back({size("a node tag"), {}});
        r.count(n, 8 * (3 + static_cast<std::size_t>(extra)) / (m.binary ? 1 : 4),
                "a $Nodes block's coordinates");
        for (std::size_t i = 0; i < n; ++i) {
            Vec3& p = m.nodes[first + i].second;
            double* c[] = {&p.x, &p.y, &p.z};
            for (double* v : c)
                *v = r.value<double>(m.binary, "a coordinate");
            for (int e = 0; e < extra; ++e)
                r.value<double>(m.binary, "a coordinate");
        }
    }
    if (m.nodes.size() != total)
        throw InputError("$Nodes declares " + std::to_string(total) + " nodes but holds " +
                         std::to_string(m.nodes.size()));
    r.end_of("Nodes");
}

// One element of entity `entity` (dimension `dim`) of type `t`, its node tags in `nodes`.
void add_element(Model& m, int dim, int entity, long long t, unsigned long long tag,
                 const unsigned long long* nodes, const ElementType& et) {
    if (dim == 3) {
        m.volumes[entity] = 1;
        if (t == msh_hex20 || t == msh_hex27) {
            ++m.quadratic[et.name];
        } else if (t != msh_hex8) {
            ++m.unsupported[et.name];
            return;
        }
        RawElement e{tag, {}};
        std::copy(nodes, nodes + 8, e.nodes.begin());
        if (t != msh_hex8) {
            e.mids = m.mid_tags.size();
            m.mid_tags.emplace_back();
            std::copy(nodes + 8, nodes + 20, m.mid_tags.back().begin());
        }
        m.hexes[entity].push_back(e);
    } else if (dim == 2) {
        m.surfaces[entity] = 1;
        if (t != msh_quad4 && t != msh_quad8 && t != msh_quad9) {
            ++m.skipped[{entity, t}];
            return;
        }
        RawElement e{tag, {}};
        std::copy(nodes, nodes + 4, e.nodes.begin());
        m.quads[entity].push_back(e);
    }
}

void read_elements(Reader& r, Model& m) {
    std::vector<unsigned long long> nodes;
    if (m.version == 2.2) {
        const std::size_t n =
            r.count(r.number<unsigned long long>("the number of elements"), 8, "$Elements");
        if (m.binary)
            r.to_next_line();
        std::vector<long long> tags;
        for (std::size_t i = 0; i < n;) {
            long long t = 0;
            std::size_t follow = 1, ntags = 0;
            if (m.binary) {
                t = r.binary<int>("an element header");
                const int f = r.binary<int>("an element header"),
                          nt = r.binary<int>("an element header");
                if (f <= 0 || nt < 0 || static_cast<std::size_t>(f) > n - i)
                    throw InputError("an element block of $Elements declares " + std::to_string(f) +
                                     " elements with " + std::to_string(nt) +
                                     " tags each, which does not fit the section");
                follow = static_cast<std::size_t>(f);
                ntags = static_cast<std::size_t>(nt);
            }
            for (std::size_t k = 0; k < follow; ++k, ++i) {
                unsigned long long tag = 0;
                tags.clear();
                if (m.binary) {
                    tag = static_cast<unsigned long long>(r.binary<int>("an element"));
                    r.count(ntags, 4, "an element's tags");
                    for (std::size_t g = 0; g < ntags; ++g)
                        tags.push_back(r.binary<int>("an element"));
                } else {
                    tag = r.number<unsigned long long>("an element tag");
                    t = r.number<long long>("an element type");
                    ntags = r.count(r.number<unsigned long long>("an element's tag count"), 2,
                                    "an element's tags");
                    for (std::size_t g = 0; g < ntags; ++g)
                        tags.push_back(r.number<long long>("an element tag"));
                }
                const ElementType et = known_type(t);
                nodes.resize(static_cast<std::size_t>(et.nodes));
                for (auto& v : nodes)
                    v = m.binary ? static_cast<unsigned long long>(r.binary<int>("an element"))
                                 : r.number<unsigned long long>("an element's node");
                // Tags: the physical group, then the elementary entity.
                const int physical = tags.empty() ? 0 : static_cast<int>(tags[0]);
                const int entity = tags.size() < 2 ? 0 : static_cast<int>(tags[1]);
                if (et.dim >= 2 && physical != 0) {
                    auto& g = m.groups[{et.dim, entity}];
                    if (std::find(g.begin(), g.end(), physical) == g.end())
                        g.push_back(physical);
                }
                add_element(m, et.dim, entity, t, tag, nodes.data(), et);
            }
        }
        r.end_of("Elements");
        return;
    }
    auto size = [&](const char* what) { return size_41(r, m, what); };
    const auto [blocks, total] = counts_41(r, m, "$Elements");
    std::size_t seen = 0;
    for (std::size_t b = 0; b < blocks; ++b) {
        const int dim = r.value<int>(m.binary, "a block's dim");
        const int entity = r.value<int>(m.binary, "a block's entity");
        const int t = r.value<int>(m.binary, "a block's type");
        const ElementType et = known_type(t);
        const std::size_t n =
            r.count(size("a block's element count"),
                    8 * (1 + static_cast<std::size_t>(et.nodes)) / (m.binary ? 1 : 4),
                    "an $Elements block");
        if (seen + n > total)
            throw InputError("$Elements holds more elements than the " + std::to_string(total) +
                             " it declares");
        seen += n;
        nodes.resize(static_cast<std::size_t>(et.nodes));
        for (std::size_t i = 0; i < n; ++i) {
            const unsigned long long tag = size("an element tag");
            for (auto& v : nodes)
                v = size("an element's node");
            add_element(m, dim, entity, t, tag, nodes.data(), et);
        }
    }
    if (seen != total)
        throw InputError("$Elements declares " + std::to_string(total) + " elements but holds " +
                         std::to_string(seen));
    r.end_of("Elements");
}

// The block (dim 3) or surface (dim 2) id of an entity: its first physical group, else itself;
// the group's name is kept.
std::int32_t group_of(const Model& m, int dim, int entity,
                      std::map<std::int32_t, std::string>& names) {
    const auto it = m.groups.find({dim, entity});
    if (it == m.groups.end() || it->second.empty())
        return entity;
    const int g = it->second.front();
    if (const auto n = m.names.find({dim, g}); n != m.names.end() && !n->second.empty())
        names[g] = n->second;
    return g;
}

} // namespace

HexMesh read_msh_native(const std::filesystem::path& file, ReadReport& report) {
    std::ifstream in(file, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    Reader r(text);
    Model m;
    bool format = false, nodes = false, elements = false;
    while (!r.at_end()) {
        const std::string_view w = r.word();
        if (w.empty() || w[0] != '$')
            throw format ? InputError("expected a section ($Nodes, $Elements, ...), found '" +
                                      shown(w) + "'")
                         : InputError("not a Gmsh mesh: it does not start with $MeshFormat");
        const std::string_view name = w.substr(1);
        // (Only sections it does not read, such as $Comments, may come before $MeshFormat.)
        if (!format && (name == "PhysicalNames" || name == "Entities" || name == "Nodes" ||
                        name == "ParametricNodes" || name == "Elements"))
            throw InputError("$" + std::string(name) + " comes before $MeshFormat");
        r.to_next_line(); // (binary data starts on the next line)
        if (name == "MeshFormat") {
            if (format)
                throw InputError("$MeshFormat appears twice");
            read_format(r, m);
            format = true;
        } else if (name == "PhysicalNames") {
            read_names(r, m);
        } else if (name == "Entities" && m.version == 4.1) {
            read_entities(r, m);
        } else if (name == "PartitionedEntities") {
            throw InputError("the mesh is partitioned, which is not read; save it again with "
                             "Gmsh unpartitioned");
        } else if (name == "Nodes" || (name == "ParametricNodes" && m.version == 2.2)) {
            if (nodes)
                throw InputError("$Nodes appears twice");
            read_nodes(r, m, name == "ParametricNodes");
            nodes = true;
        } else if (name == "Elements") {
            if (elements)
                throw InputError("$Elements appears twice");
            read_elements(r, m);
            elements = true;
        } else {
            r.skip_section(name);
        }
    }
    // (A file without $Nodes or $Elements holds no mesh: io::read says there are no hexahedra.)
    if (!format)
        throw InputError("not a Gmsh mesh: it does not start with $MeshFormat");

    HexMesh mesh;
    // Nodes in the order of their tags.
    std::sort(m.nodes.begin(), m.nodes.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t i = 1; i < m.nodes.size(); ++i)
        if (m.nodes[i].first == m.nodes[i - 1].first)
            throw InputError("node tag " + std::to_string(m.nodes[i].first) + " is defined twice");
    if (m.nodes.size() > static_cast<std::size_t>(std::numeric_limits<Index>::max()))
        throw InputError("the mesh has more nodes than hexmatch can index");
    mesh.points.resize(m.nodes.size());
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
        mesh.points[i] = m.nodes[i].second;
    auto node = [&](unsigned long long tag) {
        const auto it =
            std::lower_bound(m.nodes.begin(), m.nodes.end(), tag,
                             [](const auto& n, unsigned long long t) { return n.first < t; });
        if (it == m.nodes.end() || it->first != tag)
            throw InputError("an element refers to node tag " + std::to_string(tag) +
                             ", which the file does not define");
        return static_cast<Index>(it - m.nodes.begin());
    };
    refuse_non_hex(m.unsupported);
    report.quadratic_hexes.insert(m.quadratic.begin(), m.quadratic.end());

    // Hexes in the order of their tags, each in its entity's block.
    struct TaggedHex {
        unsigned long long tag;
        Hex nodes;
        std::int32_t block;
        std::size_t mids;
    };
    std::vector<TaggedHex> hexes;
    for (const auto& [entity, one] : m.volumes) {
        const std::int32_t block = group_of(m, 3, entity, mesh.block_names);
        if (const auto it = m.hexes.find(entity); it != m.hexes.end())
            for (const RawElement& e : it->second) {
                TaggedHex h{e.tag, {}, block, e.mids};
                for (int k = 0; k < 8; ++k)
                    h.nodes[k] = node(e.nodes[k]);
                hexes.push_back(h);
            }
    }
    std::stable_sort(hexes.begin(), hexes.end(),
                     [](const TaggedHex& a, const TaggedHex& b) { return a.tag < b.tag; });
    // (MSH 2.2 lists an element once for each physical group it is in.)
    hexes.erase(std::unique(hexes.begin(), hexes.end(),
                            [](const TaggedHex& a, const TaggedHex& b) {
                                return a.tag == b.tag && a.nodes == b.nodes;
                            }),
                hexes.end());
    mesh.hexes.reserve(hexes.size());
    for (const TaggedHex& h : hexes) {
        mesh.add_hex(h.nodes, h.block);
        if (h.mids != RawElement::none) {
            std::array<Index, 12> mids;
            for (int i = 0; i < 12; ++i)
                mids[i] = node(m.mid_tags[h.mids][i]);
            note_curved_edges(report, mesh.points, h.nodes, mids, gmsh_hex20_edges);
        }
    }

    // Quads entity by entity.
    for (const auto& [entity, one] : m.surfaces) {
        const std::int32_t surface = group_of(m, 2, entity, mesh.surface_names);
        if (const auto it = m.quads.find(entity); it != m.quads.end()) {
            std::unordered_set<unsigned long long> done; // (2.2: once per physical group)
            for (const RawElement& e : it->second) {
                if (m.version == 2.2 && !done.insert(e.tag).second)
                    continue;
                mesh.surface_quads.push_back(
                    {{node(e.nodes[0]), node(e.nodes[1]), node(e.nodes[2]), node(e.nodes[3])},
                     surface});
            }
        }
        for (const auto& [key, count] : m.skipped)
            if (key.first == entity)
                report.warnings.push_back("skipped " + std::to_string(count) +
                                          " non-quad elements on surface " +
                                          std::to_string(surface));
    }
    return mesh;
}

} // namespace hexdual::io::detail
