// Exodus II through the exodusII C library that ParaView's VTK ships. Element blocks hold the
// hexes (type HEX/HEX8); side sets (element, side) tag the boundary surfaces. The element number
// map records each hex's position in the HexMesh, so hex order survives a round trip even when
// blocks interleave.
// This file is the module libhexdual_io_exodus.so (see formats.hpp): read_exo and write_exo
// are what it exports.
#include "formats.hpp"

#include "hexdual/hex_tables.hpp"
#include "hexdual/topology.hpp"

#include <netcdf.h>
#include <vtk_exodusII.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <fstream>
#include <map>
#include <numeric>
#include <vector>

namespace hexdual::io::detail {

namespace {

// Exodus numbers a hex's sides 1..6; side_of_face[f] is the side of our face f.
constexpr std::array<int, 6> side_of_face = {4, 2, 1, 3, 5, 6};

int face_of_side(int side) {
    for (int f = 0; f < 6; ++f)
        if (side_of_face[f] == side)
            return f;
    return -1;
}

class ExodusFile {
public:
    ExodusFile(int id) : id_(id) {}
    ~ExodusFile() {
        if (id_ >= 0)
            ex_close(id_);
    }
    ExodusFile(const ExodusFile&) = delete;
    ExodusFile& operator=(const ExodusFile&) = delete;
    int id() const { return id_; }

private:
    int id_;
};

void check(int status, const char* what) {
    if (status < 0)
        throw InputError(std::string("Exodus II error while ") + what);
}

std::string entity_name(int exo, ex_entity_type type, ex_entity_id id) {
    char name[EX_MAX_NAME + 1] = {};
    if (ex_get_name(exo, type, id, name) < 0)
        return {};
    return name;
}

bool is_hex(std::string type) {
    std::transform(type.begin(), type.end(), type.begin(),
                   [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    return type.rfind("HEX", 0) == 0;
}

// Exodus II files are netCDF (classic, 64-bit offset or CDF5) or netCDF-4/HDF5 files. The
// library prints its own message for anything else, so look at the magic bytes first.
// How many bytes of data the file can hold: classic netCDF stores arrays uncompressed; a
// netCDF-4 (HDF5) file may compress, but not beyond ~1000 times.
std::uintmax_t data_capacity(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    char magic[3] = {};
    in.read(magic, 3);
    const auto size = std::filesystem::file_size(file);
    return std::string(magic, 3) == "CDF" ? size : size * 1000;
}

void check_fits(long long count, long long bytes_each, std::uintmax_t capacity, const char* what) {
    if (count < 0 || (count > 0 && static_cast<std::uintmax_t>(count) >
                                       capacity / static_cast<std::uintmax_t>(bytes_each)))
        throw InputError(std::string("the Exodus II header declares ") + std::to_string(count) +
                         " " + what + ", more than the file can hold (corrupt header?)");
}

// libnetcdf trusts the lengths in a classic file's header and allocates (and zeroes) whatever
// they say before anything else is checked, so a damaged header can cost minutes and
// gigabytes. This walks the header of a CDF-1/2/5 file (magic, record count, dimensions,
// global attributes, variables with their attributes) and refuses any length that runs past
// the file. netCDF-4 (HDF5) files are left to the HDF5 library.
//
// It also finds a file cut short (a copy or a transfer that stopped, a full disk): netCDF
// reads the missing bytes as zeros, so such a file read as a mesh with node 0 in its last
// elements, or with zeros in its side sets. Every variable's data must end within the file.
class ClassicHeader {
public:
    // `bytes`: the file's first bytes, the whole header at least; `file_size`: the whole file's.
    ClassicHeader(const std::string& bytes, std::uintmax_t file_size)
        : b_(bytes), file_size_(file_size) {}
    void check() {
        if (b_.size() < 4 || b_.compare(0, 3, "CDF") != 0)
            return;
        version_ = b_[3];
        if (version_ != 1 && version_ != 2 && version_ != 5)
            fail("unknown netCDF version");
        pos_ = 4;
        const std::uint64_t numrecs = count();
        std::vector<std::uint64_t> dims;
        list(0x0A, [&] { name(), dims.push_back(count()); }); // dimensions
        list(0x0C, [&] { attribute(); });                     // global attributes
        std::vector<Extent> vars;
        list(0x0B, [&] { // variables
            Extent v;
            v.name = name();
            const std::uint64_t ndims = count();
            need(ndims, version_ == 5 ? 8 : 4);
            for (std::uint64_t d = 0; d < ndims; ++d) {
                // libnetcdf divides by the product of a variable's dimension lengths before
                // it checks them: a dimension that does not exist, or the record dimension
                // (length 0) anywhere but first, made that product 0 (a division by zero).
                const std::uint64_t id = count();
                if (id >= dims.size())
                    fail("a variable names a dimension that does not exist");
                if (dims[id] == 0 && d > 0)
                    fail("a variable has the record dimension other than first");
                if (dims[id] == 0)
                    v.record = true;
                else
                    v.bytes = times(v.bytes, dims[id]);
            }
            list(0x0C, [&] { attribute(); });
            const std::uint64_t type = word32();
            if (type == 0 || type > (version_ == 5 ? 11u : 6u))
                fail("a variable has an unknown type");
            v.bytes = times(v.bytes, type_size(type));
            v.vsize = count();
            v.begin = version_ == 1 ? word32() : word64();
            vars.push_back(std::move(v));
        });
        check_extents(vars, numrecs);
    }

private:
    struct Extent {
        std::string name;
        bool record = false;
        std::uint64_t bytes = 1; // of its data, or of one record of it
        std::uint64_t vsize = 0; // as the header gives it: padded to 4
        std::uint64_t begin = 0;
    };
    static constexpr std::uint64_t too_big = ~std::uint64_t{0};

    const std::string& b_;
    std::uintmax_t file_size_;
    std::size_t pos_ = 0;
    int version_ = 1;

    static std::uint64_t type_size(std::uint64_t type) {
        static constexpr int size[] = {0, 1, 1, 2, 4, 4, 8, 1, 2, 4, 8, 8};
        return static_cast<std::uint64_t>(size[type]);
    }
    static std::uint64_t times(std::uint64_t a, std::uint64_t b) {
        std::uint64_t r = 0;
        return __builtin_mul_overflow(a, b, &r) ? too_big : r;
    }
    static std::uint64_t plus(std::uint64_t a, std::uint64_t b) {
        std::uint64_t r = 0;
        return __builtin_add_overflow(a, b, &r) ? too_big : r;
    }
    // A record variable's records are interleaved with the others': record r of it starts at
    // begin + r * recsize, recsize the sum of their padded sizes (unpadded if there is one).
    // Refused naming the variable whose data ends last, so the message gives the whole size.
    void check_extents(const std::vector<Extent>& vars, std::uint64_t numrecs) const {
        const bool streaming = version_ != 5 && numrecs == 0xFFFFFFFFu; // (length not known)
        std::uint64_t recsize = 0;
        std::size_t records = 0;
        for (const Extent& v : vars)
            if (v.record) {
                recsize = plus(recsize, v.vsize);
                ++records;
            }
        std::uint64_t last = 0;
        const Extent* ends_last = nullptr;
        for (const Extent& v : vars) {
            if (v.record && (streaming || numrecs == 0))
                continue;
            const std::uint64_t step = records == 1 ? v.bytes : recsize;
            const std::uint64_t end = v.record
                                          ? plus(v.begin, plus(times(numrecs - 1, step), v.bytes))
                                          : plus(v.begin, v.bytes);
            if (end > last) {
                last = end;
                ends_last = &v;
            }
        }
        if (ends_last && last > file_size_)
            throw InputError(
                "not a whole Exodus II file: its header puts data up to byte " +
                (last == too_big ? std::string("2^64") : std::to_string(last)) + " (the end of '" +
                ends_last->name + "'), but the file has " + std::to_string(file_size_) +
                " bytes (cut short by a copy or a write that stopped?); copy it again, or write "
                "it again from the program that made it");
    }

    [[noreturn]] static void fail(const std::string& why) {
        throw InputError("not a readable Exodus II file: its netCDF header is damaged (" + why +
                         ")");
    }
    void need(std::uint64_t n, std::uint64_t each) const {
        if (n > (b_.size() - pos_) / each)
            fail("a length runs past the end of the file");
    }
    std::uint64_t word32() {
        need(1, 4);
        std::uint64_t v = 0;
        for (int i = 0; i < 4; ++i)
            v = (v << 8) | static_cast<unsigned char>(b_[pos_++]);
        return v;
    }
    std::uint64_t word64() {
        need(1, 8);
        std::uint64_t v = 0;
        for (int i = 0; i < 8; ++i)
            v = (v << 8) | static_cast<unsigned char>(b_[pos_++]);
        return v;
    }
    std::uint64_t count() { return version_ == 5 ? word64() : word32(); }
    void skip(std::uint64_t bytes) {
        const std::uint64_t padded = (bytes + 3) / 4 * 4;
        need(padded, 1);
        pos_ += static_cast<std::size_t>(padded);
    }
    std::string name() {
        const std::uint64_t n = count();
        const std::size_t at = pos_;
        skip(n);
        return b_.substr(at, static_cast<std::size_t>(n));
    }
    void attribute() {
        name();
        const std::uint64_t type = word32();
        if (type == 0 || type > 11)
            fail("unknown attribute type");
        const std::uint64_t n = count();
        need(n, type_size(type));
        skip(n * type_size(type));
    }
    template <class Item>
    void list(std::uint64_t tag, Item item) {
        const std::uint64_t t = word32();
        const std::uint64_t n = count();
        if (t == 0 && n == 0)
            return; // ABSENT
        if (t != tag)
            fail("unexpected list tag");
        need(n, 4);
        for (std::uint64_t i = 0; i < n; ++i)
            item();
    }
};

// exodusII reads a few global attributes (the file's version, word sizes, int64 status, name
// length, ...) with nc_get_att_*() into a single variable on its stack, and netCDF writes
// every value the attribute has: one with 257 values smashed ex_open()'s stack (the fuzzer
// found it). An attribute of these names must hold exactly one value.
void check_scalar_attributes(int nc) {
    static constexpr std::array<const char*, 9> scalars = {"version",
                                                           "api_version",
                                                           "api version",
                                                           "floating_point_word_size",
                                                           "floating point word size",
                                                           "file_size",
                                                           "maximum_name_length",
                                                           "int64_status",
                                                           "last_written_time"};
    for (const char* name : scalars) {
        std::size_t len = 0;
        if (nc_inq_attlen(nc, NC_GLOBAL, name, &len) == NC_NOERR && len != 1)
            throw InputError(std::string("not a readable Exodus II file: its global attribute '") +
                             name + "' has " + std::to_string(len) +
                             " values where Exodus II stores one");
    }
}

// ex_get_block() reads an element block's type name (the connectivity variable's attribute
// elem_type) into a buffer of MAX_STR_LENGTH + 1 characters; for a longer name it warns that it
// will truncate, and then reads the whole attribute into that buffer all the same.
void check_type_names(int nc) {
    int nvars = 0;
    nc_inq_nvars(nc, &nvars);
    for (int v = 0; v < nvars; ++v) {
        std::size_t len = 0;
        if (nc_inq_attlen(nc, v, "elem_type", &len) != NC_NOERR || len <= MAX_STR_LENGTH + 1)
            continue;
        char name[NC_MAX_NAME + 1] = {};
        nc_inq_varname(nc, v, name);
        throw InputError("not a readable Exodus II file: the element type name of '" +
                         std::string(name) + "' has " + std::to_string(len) +
                         " characters, more than Exodus II's " + std::to_string(MAX_STR_LENGTH));
    }
}

// exodusII's id lookup frees its list of ids, but keeps the pointer, when an object type's
// status array cannot be read, and frees it again in ex_close() (a double free the fuzzer
// found). So the status and id arrays it looks up are read here first, through netCDF as it
// reads them; one that cannot be read is refused by name.
std::string unreadable_lookup_array(int nc) {
    int nvars = 0;
    nc_inq_nvars(nc, &nvars);
    for (int v = 0; v < nvars; ++v) {
        char name[NC_MAX_NAME + 1] = {};
        int ndims = 0;
        int dims[NC_MAX_VAR_DIMS] = {};
        if (nc_inq_varname(nc, v, name) != NC_NOERR || nc_inq_varndims(nc, v, &ndims) != NC_NOERR ||
            ndims > NC_MAX_VAR_DIMS || nc_inq_vardimid(nc, v, dims) != NC_NOERR)
            continue;
        const std::string n = name;
        if (!n.ends_with("_status") && !n.ends_with("_prop1"))
            continue;
        std::size_t values = 1;
        for (int d = 0; d < ndims; ++d) {
            std::size_t len = 0;
            nc_inq_dimlen(nc, dims[d], &len);
            values *= len;
        }
        if (values > (std::size_t{1} << 26))
            return n;
        std::vector<int> buffer(std::max<std::size_t>(values, 1));
        if (nc_get_var_int(nc, v, buffer.data()) != NC_NOERR)
            return n;
    }
    return {};
}

// A netCDF file that is not an Exodus II one: ex_open() needs the database version and the
// stored word size (under either of the names Exodus II has used), and fails without them.
void check_exodus_signature(int nc) {
    const auto has = [nc](const char* name) {
        return nc_inq_att(nc, NC_GLOBAL, name, nullptr, nullptr) == NC_NOERR;
    };
    const char* missing = !has("version") ? "version"
                          : !has("floating_point_word_size") && !has("floating point word size")
                              ? "floating_point_word_size"
                              : nullptr;
    if (missing)
        throw InputError(std::string("a netCDF file, but not an Exodus II one: it has no global "
                                     "attribute '") +
                         missing +
                         "'; export the mesh from its program as Exodus II, or as .vtu, .vtk or "
                         ".msh");
}

// What exodusII trusts without checking, checked through netCDF before ex_open() sees the file.
// A file netCDF cannot open is refused here with netCDF's reason: ex_open() would fail on it
// too, and print a report of the failure on stderr whatever ex_opts() says.
void check_what_exodus_trusts(const std::filesystem::path& file) {
    int nc = -1;
    if (const int rc = nc_open(file.c_str(), NC_NOWRITE, &nc); rc != NC_NOERR)
        throw InputError(std::string("not a readable Exodus II file: netCDF cannot open it (") +
                         nc_strerror(rc) +
                         "); it is damaged or truncated, so write it again from the program "
                         "that made it");
    struct Close {
        int id;
        ~Close() { nc_close(id); }
    } close{nc};
    check_exodus_signature(nc);
    check_scalar_attributes(nc);
    check_type_names(nc);
    if (const std::string bad = unreadable_lookup_array(nc); !bad.empty())
        throw InputError("not a readable Exodus II file: its array '" + bad +
                         "' (object ids or status) cannot be read as integers");
}

bool looks_like_netcdf(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    char magic[8] = {};
    in.read(magic, sizeof magic);
    const std::string m(magic, static_cast<std::size_t>(in.gcount()));
    return (m.size() >= 4 && m.compare(0, 3, "CDF") == 0 &&
            (m[3] == 1 || m[3] == 2 || m[3] == 5)) ||
           m == std::string("\x89HDF\r\n\x1a\n", 8);
}

HexMesh read_exo(const std::filesystem::path& file, ReadReport& report) {
    if (!looks_like_netcdf(file))
        throw InputError("not an Exodus II file (no netCDF or HDF5 signature)");
    {
        std::ifstream in(file, std::ios::binary);
        // The header is at the start; 16 MiB holds any real one.
        std::string head(static_cast<std::size_t>(std::min<std::uintmax_t>(
                             std::filesystem::file_size(file), std::uintmax_t{16} << 20)),
                         '\0');
        in.read(head.data(), static_cast<std::streamsize>(head.size()));
        ClassicHeader(head, std::filesystem::file_size(file)).check();
    }
    // No messages on stderr: every failure becomes an InputError. (ex_open() reports a file it
    // cannot open even so; check_what_exodus_trusts() refuses those first.)
    ex_opts(0);
    int cpu_ws = 8, io_ws = 0;
    float version = 0;
    check_what_exodus_trusts(file);
    ExodusFile exo(ex_open(file.c_str(), EX_READ, &cpu_ws, &io_ws, &version));
    if (exo.id() < 0)
        throw InputError("not a readable Exodus II file: netCDF opens it, but exodusII does not "
                         "(its header is damaged)");
    // Every buffer below holds 32-bit ints. A file written through the 64-bit API (SEACAS tools
    // do this, and so may damage) carries an int64_status attribute that ex_open() turns into a
    // 64-bit API for this handle: ids, maps and connectivity would then be written as 8 bytes
    // into 4-byte slots. Ask for the 32-bit API whatever the file says; netCDF converts, and
    // refuses values that do not fit.
    ex_set_int64_status(exo.id(), 0);
    ex_init_params par{};
    check(ex_get_init_ext(exo.id(), &par), "reading the header");
    const std::uintmax_t capacity = data_capacity(file);
    check_fits(par.num_nodes, 12, capacity, "nodes");
    check_fits(par.num_elem, 32, capacity, "elements");
    check_fits(par.num_elem_blk, 4, capacity, "element blocks");
    check_fits(par.num_side_sets, 4, capacity, "side sets");

    HexMesh mesh;
    const auto nn = static_cast<std::size_t>(par.num_nodes);
    std::vector<double> x(nn), y(nn), z(nn);
    if (nn > 0)
        // Every read below asks for exactly the count it has room for (the partial reads):
        // the whole-variable reads trust the file's own dimensions, which fuzzing showed can
        // disagree with the header, and then overrun the buffer.
        check(ex_get_partial_coord(exo.id(), 1, par.num_nodes, x.data(), y.data(),
                                   par.num_dim >= 3 ? z.data() : nullptr),
              "reading node coordinates");
    mesh.points.resize(nn);
    for (std::size_t i = 0; i < nn; ++i)
        mesh.points[i] = {x[i], y[i], z[i]};

    std::vector<int> block_ids(static_cast<std::size_t>(par.num_elem_blk));
    if (!block_ids.empty())
        check(ex_get_ids(exo.id(), EX_ELEM_BLOCK, block_ids.data()), "reading element block ids");
    std::map<std::string, long long> unsupported, quadratic;
    for (const ex_entity_id b : block_ids) {
        char type[MAX_STR_LENGTH + 1] = {};
        int num_el = 0, per_el = 0, ne = 0, nf = 0, na = 0;
        check(ex_get_block(exo.id(), EX_ELEM_BLOCK, b, type, &num_el, &per_el, &ne, &nf, &na),
              "reading an element block");
        if (num_el <= 0)
            continue;
        check_fits(num_el, 32, capacity, "elements in a block");
        // HEX20 and HEX27 list their corner nodes first, as HEX8 does.
        if (!is_hex(type) || (per_el != 8 && per_el != 20 && per_el != 27)) {
            unsupported[std::string(type) + " (" + std::to_string(per_el) + " nodes)"] += num_el;
            continue;
        }
        if (per_el != 8)
            quadratic[std::string(type) + " (" + std::to_string(per_el) + " nodes)"] += num_el;
        if (num_el > par.num_elem)
            throw InputError("element block " + std::to_string(b) +
                             " claims more elements than "
                             "the file header");
        const auto per = static_cast<std::size_t>(per_el);
        std::vector<int> conn(static_cast<std::size_t>(num_el) * per);
        check(ex_get_partial_conn(exo.id(), EX_ELEM_BLOCK, b, 1, num_el, conn.data(), nullptr,
                                  nullptr),
              "reading hex connectivity");
        for (int e = 0; e < num_el; ++e) {
            std::array<Index, 20> nodes; // the corners, and those of a HEX20's or HEX27's edges
            for (std::size_t k = 0; k < std::min<std::size_t>(per, 20); ++k) {
                // Exodus numbers nodes from 1; anything outside 1..num_nodes is refused here,
                // before it can overflow an index.
                const long long node = conn[per * static_cast<std::size_t>(e) + k];
                if (node < 1 || node > par.num_nodes)
                    throw InputError("element " + std::to_string(e + 1) + " of element block " +
                                     std::to_string(b) + " refers to node " + std::to_string(node) +
                                     ", but the file has " + std::to_string(par.num_nodes) +
                                     " nodes");
                nodes[k] = static_cast<Index>(node - 1);
            }
            Hex h;
            std::copy_n(nodes.begin(), 8, h.begin());
            mesh.add_hex(h, static_cast<std::int32_t>(b));
            if (per >= 20) {
                std::array<Index, 12> mids;
                std::copy_n(nodes.begin() + 8, 12, mids.begin());
                note_curved_edges(report, mesh.points, h, mids, exodus_hex20_edges);
            }
        }
        if (auto name = entity_name(exo.id(), EX_ELEM_BLOCK, b); !name.empty())
            mesh.block_names[static_cast<std::int32_t>(b)] = name;
    }
    refuse_non_hex(unsupported);
    report.quadratic_hexes.insert(quadratic.begin(), quadratic.end());
    check_indices(mesh);
    const auto file_order_hexes = mesh.hexes; // in Exodus element order, for the side sets

    std::vector<int> set_ids(static_cast<std::size_t>(par.num_side_sets));
    if (!set_ids.empty())
        check(ex_get_ids(exo.id(), EX_SIDE_SET, set_ids.data()), "reading side set ids");
    for (const ex_entity_id s : set_ids) {
        int num_sides = 0, num_df = 0;
        check(ex_get_set_param(exo.id(), EX_SIDE_SET, s, &num_sides, &num_df),
              "reading a side set");
        check_fits(num_sides, 8, capacity, "sides in a side set");
        if (num_sides <= 0)
            continue;
        std::vector<int> elems(static_cast<std::size_t>(num_sides)),
            sides(static_cast<std::size_t>(num_sides));
        check(
            ex_get_partial_set(exo.id(), EX_SIDE_SET, s, 1, num_sides, elems.data(), sides.data()),
            "reading side set members");
        for (int i = 0; i < num_sides; ++i) {
            const int e = elems[i] - 1, f = face_of_side(sides[i]);
            if (e < 0 || e >= static_cast<int>(file_order_hexes.size()) || f < 0)
                throw InputError("side set " + std::to_string(s) + " refers to element " +
                                 std::to_string(elems[i]) + " side " + std::to_string(sides[i]) +
                                 ", which is not a hex side in this file");
            const auto& h = file_order_hexes[e];
            const auto& fn = hex::faces[f];
            mesh.surface_quads.push_back(
                {{h[fn[0]], h[fn[1]], h[fn[2]], h[fn[3]]}, static_cast<std::int32_t>(s)});
        }
        if (auto name = entity_name(exo.id(), EX_SIDE_SET, s); !name.empty())
            mesh.surface_names[static_cast<std::int32_t>(s)] = name;
    }

    // Restore the HexMesh order that write_exodus recorded in the element number map. The map
    // has an entry for each of the file's num_elem elements (the library writes them all), so it
    // is read only when every element was a hex.
    std::vector<int> map(static_cast<std::size_t>(par.num_elem));
    if (!map.empty() && map.size() == mesh.hexes.size() &&
        ex_get_partial_id_map(exo.id(), EX_ELEM_MAP, 1, static_cast<std::int64_t>(map.size()),
                              map.data()) >= 0) {
        std::vector<char> seen(map.size(), 0);
        bool permutation = true;
        for (int m : map) {
            permutation =
                permutation && m >= 1 && m <= static_cast<int>(map.size()) && !seen[m - 1];
            if (permutation)
                seen[m - 1] = 1;
        }
        if (permutation) {
            auto hexes = mesh.hexes;
            auto block = mesh.block;
            for (std::size_t i = 0; i < map.size(); ++i) {
                mesh.hexes[map[i] - 1] = hexes[i];
                mesh.block[map[i] - 1] = block[i];
            }
        }
    }
    return mesh;
}

void write_exo(const HexMesh& mesh, const std::filesystem::path& file, const MidEdgeNodes* mid) {
    ex_opts(0);
    int cpu_ws = 8, io_ws = 8;
    ExodusFile exo(ex_create(file.c_str(), EX_CLOBBER, &cpu_ws, &io_ws));
    if (exo.id() < 0)
        throw InputError("cannot create the Exodus II file " + file.string());

    std::map<std::int32_t, std::vector<Index>> blocks; // block id -> hexes in mesh order
    for (Index h = 0; h < mesh.num_hexes(); ++h)
        blocks[mesh.block[h]].push_back(h);
    std::map<std::int32_t, std::vector<std::pair<int, int>>> sides; // surface -> (elem, side)
    std::vector<int> exo_number(mesh.hexes.size()); // mesh hex -> 1-based Exodus element
    int next = 1;
    for (const auto& [b, hs] : blocks)
        for (Index h : hs)
            exo_number[h] = next++;
    if (!mesh.surface_quads.empty()) {
        const Topology topo(mesh);
        for (const auto& sq : mesh.surface_quads) {
            const Index q = topo.find_quad(sq.nodes);
            if (q < 0 || !topo.is_boundary_quad(q))
                continue; // not a boundary face of this mesh: Exodus cannot say it as a side
            const HexSlot slot = topo.quad_hexes(q)[0];
            sides[sq.surface].push_back({exo_number[slot.hex], side_of_face[slot.local]});
        }
    }

    const std::int64_t nodes = mesh.num_points() + (mid ? std::ssize(mid->points) : 0);
    check(ex_put_init(exo.id(), "hexmatch", 3, nodes, mesh.num_hexes(),
                      static_cast<int64_t>(blocks.size()), 0, static_cast<int64_t>(sides.size())),
          "writing the header");
    std::vector<double> x, y, z;
    x.reserve(static_cast<std::size_t>(nodes));
    y.reserve(static_cast<std::size_t>(nodes));
    z.reserve(static_cast<std::size_t>(nodes));
    for (const Array<Vec3>* pts : {&mesh.points, mid ? &mid->points : nullptr})
        for (std::size_t i = 0; pts && i < pts->size(); ++i) {
            x.push_back((*pts)[i].x);
            y.push_back((*pts)[i].y);
            z.push_back((*pts)[i].z);
        }
    check(ex_put_coord(exo.id(), x.data(), y.data(), z.data()), "writing coordinates");
    const char* coord_names[] = {"x", "y", "z"};
    check(ex_put_coord_names(exo.id(), const_cast<char**>(coord_names)), "writing coord names");
    for (const auto& [b, hs] : blocks) {
        const int per = mid ? 20 : 8;
        check(ex_put_block(exo.id(), EX_ELEM_BLOCK, b, mid ? "HEX20" : "HEX8",
                           static_cast<int64_t>(hs.size()), per, 0, 0, 0),
              "writing an element block");
        std::vector<int> conn;
        conn.reserve(hs.size() * static_cast<std::size_t>(per));
        for (Index h : hs) {
            for (Index v : mesh.hexes[h])
                conn.push_back(v + 1);
            if (mid)
                for (int e : exodus_hex20_edges)
                    conn.push_back(mid->hexes[h][e] + 1);
        }
        check(ex_put_conn(exo.id(), EX_ELEM_BLOCK, b, conn.data(), nullptr, nullptr),
              "writing connectivity");
        if (auto it = mesh.block_names.find(b); it != mesh.block_names.end())
            check(ex_put_name(exo.id(), EX_ELEM_BLOCK, b, it->second.c_str()), "naming a block");
    }
    std::vector<int> map(mesh.hexes.size());
    for (Index h = 0; h < mesh.num_hexes(); ++h)
        map[exo_number[h] - 1] = h + 1;
    if (!map.empty())
        check(ex_put_id_map(exo.id(), EX_ELEM_MAP, map.data()), "writing the element map");
    for (const auto& [s, list] : sides) {
        check(ex_put_set_param(exo.id(), EX_SIDE_SET, s, static_cast<int64_t>(list.size()), 0),
              "writing a side set");
        std::vector<int> el, sd;
        for (const auto& [e, side] : list) {
            el.push_back(e);
            sd.push_back(side);
        }
        check(ex_put_set(exo.id(), EX_SIDE_SET, s, el.data(), sd.data()), "writing side set");
        if (auto it = mesh.surface_names.find(s); it != mesh.surface_names.end())
            check(ex_put_name(exo.id(), EX_SIDE_SET, s, it->second.c_str()), "naming a side set");
    }
}

} // namespace

} // namespace hexdual::io::detail

extern "C" __attribute__((visibility("default"))) const hexdual::io::detail::ExodusModule*
hexdual_io_exodus_module() {
    static const hexdual::io::detail::ExodusModule module{&hexdual::io::detail::read_exo,
                                                          &hexdual::io::detail::write_exo};
    return &module;
}
