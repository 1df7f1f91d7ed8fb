// Exodus II files as other tools write them, and as damage leaves them. A file stored with 64-bit
// ids and connectivity, or as netCDF-4, reads like any other; a file whose int64_status attribute
// claims the 64-bit *API* (a damaged file the fuzzer found, which made ex_open() write ids as 8
// bytes into hexdual's 4-byte buffers: a heap overflow) reads with 32-bit buffers all the same.
// What exodusII would overflow on, a file netCDF cannot open, netCDF data that is not Exodus II
// and a file cut short are refused, each with a message that says so.
#include "hexdual/io.hpp"
#include "meshes.hpp"

#include <gtest/gtest.h>
#include <netcdf.h>
#include <vtk_exodusII.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

using namespace hexdual;
namespace fs = std::filesystem;

namespace {

struct Coordinates {
    std::vector<double> x, y, z;
};
// The 12 nodes of a 2 x 1 x 1 grid of unit cubes, x fastest.
Coordinates grid_nodes() {
    Coordinates c;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 3; ++i) {
                c.x.push_back(i);
                c.y.push_back(j);
                c.z.push_back(k);
            }
    return c;
}

// A 2 x 1 x 1 grid (12 nodes, 2 hexes) in element block 5, with side set 3 on the two x- and
// x+ faces, all ids and connectivity stored and passed as 64-bit ints. `format`: 0 (netCDF's
// classic 64-bit-offset format) or EX_NETCDF4 (HDF5).
void write_int64_exodus(const fs::path& file, int format = 0) {
    int cpu_ws = 8, io_ws = 8;
    const int id = ex_create(file.c_str(), EX_CLOBBER | EX_ALL_INT64_DB | EX_ALL_INT64_API | format,
                             &cpu_ws, &io_ws);
    ASSERT_GE(id, 0);
    ASSERT_EQ(ex_int64_status(id) & EX_ALL_INT64_API, EX_ALL_INT64_API);
    ASSERT_EQ(ex_put_init(id, "int64", 3, 12, 2, 1, 0, 1), 0);
    Coordinates c = grid_nodes();
    auto& [x, y, z] = c;
    ASSERT_EQ(ex_put_coord(id, x.data(), y.data(), z.data()), 0);
    ASSERT_EQ(ex_put_block(id, EX_ELEM_BLOCK, 5, "HEX8", 2, 8, 0, 0, 0), 0);
    auto n = [](int i, int j, int k) { return std::int64_t{1} + i + 3 * (j + 2 * k); };
    std::vector<std::int64_t> conn;
    for (int i = 0; i < 2; ++i)
        for (const std::int64_t v : {n(i, 0, 0), n(i + 1, 0, 0), n(i + 1, 1, 0), n(i, 1, 0),
                                     n(i, 0, 1), n(i + 1, 0, 1), n(i + 1, 1, 1), n(i, 1, 1)})
            conn.push_back(v);
    ASSERT_EQ(ex_put_conn(id, EX_ELEM_BLOCK, 5, conn.data(), nullptr, nullptr), 0);
    ASSERT_EQ(ex_put_set_param(id, EX_SIDE_SET, 3, 2, 0), 0);
    const std::vector<std::int64_t> elems{1, 2}, sides{4, 2}; // Exodus hex faces: 4 x-, 2 x+
    ASSERT_EQ(ex_put_set(id, EX_SIDE_SET, 3, elems.data(), sides.data()), 0);
    ASSERT_EQ(ex_close(id), 0);
}

std::string file_bytes(const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// The message io::read() refuses `file` with, or "" when it reads it.
std::string refusal(const fs::path& file) {
    try {
        (void)io::read(file);
    } catch (const InputError& e) {
        return e.what();
    }
    return {};
}

// refusal(file), and what reading it printed on stderr (nothing, for any file).
struct Quiet {
    std::string why, said;
};
Quiet quiet_refusal(const fs::path& file) {
    testing::internal::CaptureStderr();
    Quiet q;
    q.why = refusal(file);
    q.said = testing::internal::GetCapturedStderr();
    return q;
}

} // namespace

TEST(Exodus, AFileWrittenThroughThe64BitApiReadsLikeAnyOther) {
    const fs::path dir = fs::temp_directory_path() / ("hexdual-exo64-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const fs::path file = dir / "int64.exo";
    write_int64_exodus(file);
    const HexMesh m = io::read(file);
    fs::remove_all(dir);
    ASSERT_EQ(m.num_points(), 12);
    ASSERT_EQ(m.num_hexes(), 2);
    EXPECT_EQ(m.block[0], 5);
    EXPECT_EQ(m.block[1], 5);
    EXPECT_EQ(m.hexes[1], (Hex{1, 2, 5, 4, 7, 8, 11, 10}));
    EXPECT_EQ(m.points[11].x, 2);
    EXPECT_EQ(m.points[11].z, 1);
    ASSERT_EQ(m.surface_quads.size(), 2u);
    for (const SurfaceQuad& q : m.surface_quads)
        EXPECT_EQ(q.surface, 3);
}

TEST(Exodus, AnInt64StatusAttributeClaimingThe64BitApiDoesNotOverflowTheReader) {
    const fs::path dir = fs::temp_directory_path() / ("hexdual-exoapi-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const fs::path file = dir / "api.exo";
    HexMesh want = make_grid(3, 2, 2);
    io::write(want, file);
    // What a damaged file can say: "this handle uses the 64-bit API for ids, maps and bulk data".
    int nc = -1;
    ASSERT_EQ(nc_open(file.c_str(), NC_WRITE, &nc), NC_NOERR);
    ASSERT_EQ(nc_redef(nc), NC_NOERR);
    const int api = EX_ALL_INT64_API;
    ASSERT_EQ(nc_put_att_int(nc, NC_GLOBAL, "int64_status", NC_INT, 1, &api), NC_NOERR);
    ASSERT_EQ(nc_close(nc), NC_NOERR);
    const HexMesh got = io::read(file);
    fs::remove_all(dir);
    ASSERT_EQ(got.num_points(), want.num_points());
    ASSERT_EQ(got.num_hexes(), want.num_hexes());
    for (Index h = 0; h < want.num_hexes(); ++h)
        EXPECT_EQ(got.hexes[h], want.hexes[h]) << "hex " << h;
    EXPECT_EQ(got.surface_quads.size(), want.surface_quads.size());
}

// exodusII reads int64_status (and the version, word sizes, name length) into one int on its
// stack; netCDF writes all the values an attribute has. A damaged file whose int64_status has 257
// values (the fuzzer found one) smashed ex_open()'s stack. Refused, by name, before exodusII
// opens the file.
TEST(Exodus, AnInt64StatusAttributeWithManyValuesIsRefusedByName) {
    const fs::path dir = fs::temp_directory_path() / ("hexdual-exoatt-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const fs::path file = dir / "att.exo";
    io::write(make_grid(2, 2, 2), file);
    int nc = -1;
    ASSERT_EQ(nc_open(file.c_str(), NC_WRITE, &nc), NC_NOERR);
    ASSERT_EQ(nc_redef(nc), NC_NOERR);
    const std::vector<int> values(257, 0);
    ASSERT_EQ(nc_put_att_int(nc, NC_GLOBAL, "int64_status", NC_INT, values.size(), values.data()),
              NC_NOERR);
    ASSERT_EQ(nc_close(nc), NC_NOERR);
    const auto size_before = fs::file_size(file);
    try {
        (void)io::read(file);
        ADD_FAILURE() << "a file whose int64_status has 257 values was read";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("'int64_status' has 257 values"), std::string::npos)
            << e.what();
    }
    EXPECT_EQ(fs::file_size(file), size_before); // the input is left as it was
    fs::remove_all(dir);
}

// ex_get_block() reads an element block's type name into MAX_STR_LENGTH + 1 characters: for a
// longer one it warns that it will truncate, then reads it whole into that buffer. Refused first.
TEST(Exodus, AnElementTypeNameLongerThanExodusAllowsIsRefusedByName) {
    const fs::path dir =
        fs::temp_directory_path() / ("hexdual-exotype-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const fs::path file = dir / "type.exo";
    io::write(make_grid(2, 2, 2), file);
    int nc = -1, conn = -1;
    ASSERT_EQ(nc_open(file.c_str(), NC_WRITE, &nc), NC_NOERR);
    ASSERT_EQ(nc_inq_varid(nc, "connect1", &conn), NC_NOERR);
    ASSERT_EQ(nc_redef(nc), NC_NOERR);
    const std::string type = "HEX8" + std::string(300, 'X');
    ASSERT_EQ(nc_put_att_text(nc, conn, "elem_type", type.size(), type.c_str()), NC_NOERR);
    ASSERT_EQ(nc_close(nc), NC_NOERR);
    try {
        (void)io::read(file);
        ADD_FAILURE() << "a block whose type name has 304 characters was read";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("'connect1' has 304 characters"), std::string::npos)
            << e.what();
    }
    fs::remove_all(dir);
}

// A file with the HDF5 signature that netCDF cannot open (damaged, or cut short). ex_open() would
// print eight lines of its own on stderr, whatever ex_opts() says, and the error said only "not
// readable". Refused with netCDF's reason, and with nothing on stderr.
TEST(Exodus, AFileNetCdfCannotOpenIsRefusedWithItsReasonAndNothingOnStderr) {
    const fs::path dir = fs::temp_directory_path() / ("hexdual-exohdf-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const fs::path file = dir / "cut.exo";
    std::ofstream(file, std::ios::binary)
        << std::string("\x89HDF\r\n\x1a\n", 8) << std::string(200, '\x07');
    const auto [what, said] = quiet_refusal(file);
    fs::remove_all(dir);
    EXPECT_NE(what.find("netCDF cannot open it (NetCDF: "), std::string::npos) << what;
    EXPECT_NE(what.find("write it again"), std::string::npos) << what;
    EXPECT_EQ(said, "");
}

// A netCDF file that is not an Exodus II one (any other netCDF data, named .exo) is refused as
// such, naming what it lacks and what to do.
TEST(Exodus, ANetCdfFileThatIsNotExodusIsRefusedAsSuch) {
    const fs::path dir = fs::temp_directory_path() / ("hexdual-exonot-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const fs::path file = dir / "field.exo";
    int nc = -1, dim = -1, var = -1;
    ASSERT_EQ(nc_create(file.c_str(), NC_CLOBBER, &nc), NC_NOERR);
    ASSERT_EQ(nc_def_dim(nc, "n", 3, &dim), NC_NOERR);
    ASSERT_EQ(nc_def_var(nc, "temperature", NC_DOUBLE, 1, &dim, &var), NC_NOERR);
    ASSERT_EQ(nc_enddef(nc), NC_NOERR);
    const double t[3] = {290, 300, 310};
    ASSERT_EQ(nc_put_var_double(nc, var, t), NC_NOERR);
    ASSERT_EQ(nc_close(nc), NC_NOERR);
    const auto [what, said] = quiet_refusal(file);
    fs::remove_all(dir);
    EXPECT_NE(what.find("a netCDF file, but not an Exodus II one: it has no global attribute "
                        "'version'"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("as .vtu"), std::string::npos) << what;
    EXPECT_EQ(said, "");
}

// netCDF reads the bytes missing from a file cut short as zeros: such a file read as a mesh whose
// last elements or side sets held zeros, or with the last byte gone, as if nothing were wrong.
// Refused wherever it is cut, naming a variable whose data runs past the end, and what to do.
TEST(Exodus, AFileCutShortIsRefusedWhereverItIsCut) {
    const fs::path dir = fs::temp_directory_path() / ("hexdual-exocut-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const fs::path whole = dir / "whole.exo", cut = dir / "cut.exo";
    const HexMesh m = make_grid(4, 3, 2);
    io::write(m, whole);
    const std::string bytes = file_bytes(whole);
    EXPECT_EQ(io::read(whole).num_hexes(), m.num_hexes());
    int refused = 0;
    for (const std::size_t keep : {bytes.size() - 1, bytes.size() - 8, bytes.size() * 3 / 4,
                                   bytes.size() / 2, std::size_t{2000}}) {
        std::ofstream(cut, std::ios::binary | std::ios::trunc) << bytes.substr(0, keep);
        const std::string why = refusal(cut);
        EXPECT_NE(why.find("not a whole Exodus II file: its header puts data up to byte " +
                           std::to_string(bytes.size()) + " (the end of '"),
                  std::string::npos)
            << "cut to " << keep << " of " << bytes.size() << " bytes: " << why;
        EXPECT_NE(why.find("but the file has " + std::to_string(keep) + " bytes"),
                  std::string::npos)
            << why;
        EXPECT_NE(why.find("copy it again"), std::string::npos) << why;
        refused += !why.empty();
    }
    EXPECT_EQ(refused, 5);
    fs::remove_all(dir);
}

// Record variables (time steps of results) are laid out record by record, interleaved: a whole
// file with three time steps of two nodal results reads, and the same file short of its last
// bytes is refused, naming a record variable.
TEST(Exodus, AFileWithTimeStepsReadsWholeAndIsRefusedCutShort) {
    const fs::path dir =
        fs::temp_directory_path() / ("hexdual-exostep-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const fs::path whole = dir / "steps.exo", cut = dir / "cut.exo";
    const HexMesh m = make_grid(3, 2, 2);
    io::write(m, whole);
    {
        int cpu_ws = 8, io_ws = 0;
        float version = 0;
        const int id = ex_open(whole.c_str(), EX_WRITE, &cpu_ws, &io_ws, &version);
        ASSERT_GE(id, 0);
        ASSERT_EQ(ex_put_variable_param(id, EX_NODAL, 2), 0);
        std::vector<double> values(static_cast<std::size_t>(m.num_points()));
        for (int step = 1; step <= 3; ++step) {
            const double t = 0.5 * step;
            ASSERT_EQ(ex_put_time(id, step, &t), 0);
            for (int var = 1; var <= 2; ++var) {
                for (std::size_t i = 0; i < values.size(); ++i)
                    values[i] = step * 100.0 + var * 10.0 + static_cast<double>(i);
                ASSERT_EQ(ex_put_var(id, step, EX_NODAL, var, 1,
                                     static_cast<int64_t>(values.size()), values.data()),
                          0);
            }
        }
        ASSERT_EQ(ex_close(id), 0);
    }
    const HexMesh got = io::read(whole);
    EXPECT_EQ(got.num_points(), m.num_points());
    EXPECT_EQ(got.num_hexes(), m.num_hexes());
    const std::string bytes = file_bytes(whole);
    std::ofstream(cut, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 4);
    const std::string why = refusal(cut);
    // (the last record's last variable ends the file exactly)
    EXPECT_NE(why.find("up to byte " + std::to_string(bytes.size()) + " (the end of 'vals_nod_var"),
              std::string::npos)
        << why;
    fs::remove_all(dir);
}

// Recent SEACAS tools and Cubit write Exodus II as netCDF-4 (HDF5). Such a file reads like a
// classic one; cut short, it is refused with netCDF's reason (HDF5 finds it, not the classic
// header walk), and nothing on stderr.
TEST(Exodus, AFileStoredAsNetCdf4ReadsLikeAnyOtherAndCutShortIsRefused) {
    const fs::path dir = fs::temp_directory_path() / ("hexdual-exonc4-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const fs::path file = dir / "hdf5.exo", cut = dir / "cut.exo";
    write_int64_exodus(file, EX_NETCDF4);
    const std::string bytes = file_bytes(file);
    ASSERT_EQ(bytes.compare(0, 4, "\x89HDF"), 0) << "not written as netCDF-4";
    const HexMesh m = io::read(file);
    ASSERT_EQ(m.num_points(), 12);
    ASSERT_EQ(m.num_hexes(), 2);
    EXPECT_EQ(m.block[1], 5);
    EXPECT_EQ(m.hexes[1], (Hex{1, 2, 5, 4, 7, 8, 11, 10}));
    ASSERT_EQ(m.surface_quads.size(), 2u);
    EXPECT_EQ(m.surface_quads[0].surface, 3);
    std::ofstream(cut, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
    const auto [why, said] = quiet_refusal(cut);
    fs::remove_all(dir);
    EXPECT_NE(why.find("netCDF cannot open it (NetCDF: "), std::string::npos) << why;
    EXPECT_EQ(said, "");
}

// An Exodus II block of HEX20 (Cubit and SEACAS write them for quadratic models): refused by
// default, naming it; on its corners (the first 8 of each element's 20 nodes), the 2 x 1 x 1
// grid with its side set, the 30 other nodes dropped.
TEST(Exodus, AHex20BlockReadsOnItsCornersWithItsSideSet) {
    const fs::path dir = fs::temp_directory_path() / ("hexdual-exo20-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const fs::path file = dir / "hex20.exo";
    {
        int cpu_ws = 8, io_ws = 8;
        const int id = ex_create(file.c_str(), EX_CLOBBER, &cpu_ws, &io_ws);
        ASSERT_GE(id, 0);
        const int corners = 12, mids = 2 * 12 + 6; // (each hex's own mid nodes, and 6 unused)
        ASSERT_EQ(ex_put_init(id, "hex20", 3, corners + mids, 2, 1, 0, 1), 0);
        Coordinates c = grid_nodes();
        auto& [x, y, z] = c;
        for (int m = 0; m < mids; ++m) {
            x.push_back(0.5);
            y.push_back(0.5);
            z.push_back(0.01 * m);
        }
        ASSERT_EQ(ex_put_coord(id, x.data(), y.data(), z.data()), 0);
        ASSERT_EQ(ex_put_block(id, EX_ELEM_BLOCK, 9, "HEX20", 2, 20, 0, 0, 0), 0);
        auto n = [](int i, int j, int k) { return 1 + i + 3 * (j + 2 * k); };
        std::vector<int> conn;
        for (int i = 0; i < 2; ++i) {
            for (const int v : {n(i, 0, 0), n(i + 1, 0, 0), n(i + 1, 1, 0), n(i, 1, 0), n(i, 0, 1),
                                n(i + 1, 0, 1), n(i + 1, 1, 1), n(i, 1, 1)})
                conn.push_back(v);
            for (int m = 0; m < 12; ++m)
                conn.push_back(corners + 1 + 12 * i + m);
        }
        ASSERT_EQ(ex_put_conn(id, EX_ELEM_BLOCK, 9, conn.data(), nullptr, nullptr), 0);
        ASSERT_EQ(ex_put_set_param(id, EX_SIDE_SET, 3, 2, 0), 0);
        const std::vector<int> elems{1, 2}, sides{4, 2}; // Exodus hex faces: 4 x-, 2 x+
        ASSERT_EQ(ex_put_set(id, EX_SIDE_SET, 3, elems.data(), sides.data()), 0);
        ASSERT_EQ(ex_close(id), 0);
    }
    const std::string why = refusal(file);
    EXPECT_NE(why.find("quadratic hexahedra (2 HEX20 (20 nodes))"), std::string::npos) << why;
    io::ReadOptions corners;
    corners.quadratic = io::Quadratic::corners;
    io::ReadReport rep;
    const HexMesh m = io::read(file, &rep, corners);
    fs::remove_all(dir);
    ASSERT_EQ(m.num_points(), 12);
    ASSERT_EQ(m.num_hexes(), 2);
    EXPECT_EQ(m.block[1], 9);
    EXPECT_EQ(m.hexes[1], (Hex{1, 2, 5, 4, 7, 8, 11, 10}));
    EXPECT_EQ(m.points[11].x, 2);
    ASSERT_EQ(m.surface_quads.size(), 2u);
    EXPECT_EQ(m.surface_quads[0].surface, 3);
    ASSERT_EQ(rep.warnings.size(), 1u);
    EXPECT_NE(rep.warnings[0].find("30 nodes no hex uses were dropped"), std::string::npos)
        << rep.warnings[0];
}
