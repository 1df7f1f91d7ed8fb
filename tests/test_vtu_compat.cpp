// hexdual's own .vtu reader and writer against VTK's: VTK (and so ParaView) must read what
// hexdual writes, and hexdual must read whatever VTK writes: ASCII, base64 or raw, inline or
// appended, no compressor, LZ4, zlib or LZMA, UInt32 or UInt64 headers, either byte order.
#include "hexdual/io.hpp"

#include "meshes.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace hexdual;
namespace fs = std::filesystem;

namespace {

HexMesh sample() {
    HexMesh m = make_grid(3, 2, 2);
    test::perturb(m, 0.1, 5);
    for (Index h = 0; h < m.num_hexes(); ++h)
        m.block[h] = h < 6 ? 4 : 9;
    m.block_names = {{4, "core"}, {9, "shell"}};
    return m;
}

fs::path temp(const std::string& name) {
    return fs::temp_directory_path() / ("hexdual-vtu-" + std::to_string(::getpid()) + name);
}

} // namespace

TEST(VtuCompat, VtkReadsWhatHexdualWrites) {
    const HexMesh m = sample();
    const fs::path f = temp("ours.vtu");
    io::write(m, f);
    vtkNew<vtkXMLUnstructuredGridReader> r;
    r->SetFileName(f.c_str());
    r->Update();
    vtkUnstructuredGrid* g = r->GetOutput();
    ASSERT_EQ(g->GetNumberOfPoints(), m.num_points());
    ASSERT_EQ(g->GetNumberOfCells(),
              static_cast<vtkIdType>(m.hexes.size() + m.surface_quads.size()));
    for (Index i = 0; i < m.num_points(); i += 7) {
        double p[3];
        g->GetPoint(i, p);
        EXPECT_EQ(Vec3(p[0], p[1], p[2]), m.points[i]);
    }
    EXPECT_EQ(g->GetCellType(0), VTK_HEXAHEDRON);
    EXPECT_EQ(g->GetCellType(m.num_hexes()), VTK_QUAD);
    vtkIdType n;
    const vtkIdType* ids;
    g->GetCellPoints(5, n, ids);
    ASSERT_EQ(n, 8);
    for (int k = 0; k < 8; ++k)
        EXPECT_EQ(ids[k], m.hexes[5][k]);
    vtkDataArray* e = g->GetCellData()->GetArray("CellEntityIds");
    ASSERT_NE(e, nullptr);
    EXPECT_EQ(e->GetTuple1(0), 4);
    EXPECT_EQ(e->GetTuple1(11), 9);
    EXPECT_EQ(e->GetTuple1(m.num_hexes()), m.surface_quads[0].surface);
    auto* names = vtkStringArray::SafeDownCast(g->GetFieldData()->GetAbstractArray("BlockNames"));
    ASSERT_NE(names, nullptr);
    ASSERT_EQ(names->GetNumberOfValues(), 2);
    EXPECT_EQ(names->GetValue(1), "9:shell");
    fs::remove(f);
}

class VtkWritten : public ::testing::TestWithParam<int> {};

// Every layout VTK's writer makes, all read by hexdual's own reader: 0: LZ4 + UInt32 headers
// (VTK's defaults with LZ4), 1: zlib, 2: raw + UInt64, 3: ASCII, 4: base64 binary, 5: big-endian
// appended zlib, 6: big-endian base64 LZ4, 7: base64-encoded appended zlib, 8: LZMA,
// 9: uncompressed base64 with UInt64 headers, 10: uncompressed base64-encoded appended data,
// 11: big-endian raw appended data with UInt64 headers, 12: big-endian ASCII.
TEST_P(VtkWritten, HexdualReadsItBackExactly) {
    const HexMesh m = sample();
    const fs::path ours = temp("src.vtu");
    io::write(m, ours);
    vtkNew<vtkXMLUnstructuredGridReader> r;
    r->SetFileName(ours.c_str());
    r->Update();
    const fs::path f = temp("vtk.vtu");
    vtkNew<vtkXMLUnstructuredGridWriter> w;
    w->SetInputData(r->GetOutput());
    w->SetFileName(f.c_str());
    switch (GetParam()) {
    case 0:
        w->SetCompressorTypeToLZ4();
        break;
    case 1:
        w->SetCompressorTypeToZLib();
        break;
    case 2:
        w->SetCompressorTypeToNone();
        w->SetHeaderTypeToUInt64();
        break;
    case 3:
        w->SetDataModeToAscii();
        break;
    case 4:
        w->SetDataModeToBinary();
        break;
    case 5:
        w->SetByteOrderToBigEndian();
        w->SetCompressorTypeToZLib();
        w->SetDataModeToAppended();
        w->EncodeAppendedDataOff();
        break;
    case 6:
        w->SetByteOrderToBigEndian();
        w->SetCompressorTypeToLZ4();
        w->SetDataModeToBinary();
        break;
    case 7:
        w->SetCompressorTypeToZLib();
        w->SetDataModeToAppended();
        w->EncodeAppendedDataOn();
        break;
    case 8:
        w->SetCompressorTypeToLZMA();
        w->SetDataModeToAppended();
        w->EncodeAppendedDataOff();
        break;
    case 9:
        w->SetCompressorTypeToNone();
        w->SetHeaderTypeToUInt64();
        w->SetDataModeToBinary();
        break;
    case 10:
        w->SetCompressorTypeToNone();
        w->SetDataModeToAppended();
        w->EncodeAppendedDataOn();
        break;
    case 11:
        w->SetByteOrderToBigEndian();
        w->SetCompressorTypeToNone();
        w->SetHeaderTypeToUInt64();
        w->SetDataModeToAppended();
        w->EncodeAppendedDataOff();
        break;
    case 12:
        w->SetByteOrderToBigEndian();
        w->SetDataModeToAscii();
        break;
    }
    if (GetParam() <= 2) {
        w->SetDataModeToAppended();
        w->EncodeAppendedDataOff();
    }
    ASSERT_EQ(w->Write(), 1);
    {
        // The file really has the layout this case names.
        static const char* const marks[] = {
            "vtkLZ4DataCompressor",     "vtkZLibDataCompressor", "header_type=\"UInt64\"",
            "format=\"ascii\"",         "format=\"binary\"",     "byte_order=\"BigEndian\"",
            "byte_order=\"BigEndian\"", "encoding=\"base64\"",   "vtkLZMADataCompressor",
            "header_type=\"UInt64\"",   "encoding=\"base64\"",   "encoding=\"raw\"",
            "byte_order=\"BigEndian\""};
        std::ifstream in(f, std::ios::binary);
        const std::string text{std::istreambuf_iterator<char>(in), {}};
        EXPECT_NE(text.find(marks[GetParam()]), std::string::npos) << marks[GetParam()];
        if (GetParam() == 9 || GetParam() == 10 || GetParam() == 11) {
            EXPECT_EQ(text.find("compressor="), std::string::npos);
        }
    }
    const HexMesh back = io::read(f);
    EXPECT_EQ(back.hexes, m.hexes);
    EXPECT_EQ(back.block, m.block);
    EXPECT_EQ(back.block_names, m.block_names);
    EXPECT_EQ(back.surface_quads.size(), m.surface_quads.size());
    if (GetParam() != 3 && GetParam() != 12) { // VTK's ASCII output rounds coordinates
        EXPECT_EQ(back.points, m.points);
    }
    fs::remove(ours);
    fs::remove(f);
}

INSTANTIATE_TEST_SUITE_P(Layouts, VtkWritten, ::testing::Range(0, 13));

TEST(VtuCompat, CorruptCompressedBlocksAreRefusedNotTrusted) {
    const HexMesh m = make_grid(6, 6, 6);
    const fs::path f = temp("corrupt.vtu");
    io::write(m, f);
    std::string bytes;
    {
        std::ifstream in(f, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    // Flip bytes well inside the appended data.
    const std::size_t at = bytes.find("<AppendedData") + 400;
    for (std::size_t i = at; i < at + 64 && i < bytes.size(); ++i)
        bytes[i] = static_cast<char>(bytes[i] ^ 0x5a);
    std::ofstream(f, std::ios::binary) << bytes;
    try {
        const HexMesh back = io::read(f);
        // If the damage happened to decode, the mesh must still be valid-index data.
        check_indices(back);
    } catch (const InputError&) {
    }
    fs::remove(f);
}

TEST(VtuCompat, HighlyCompressibleArraysReadBack) {
    // One block id for 64,000 hexes compresses about 250 times: still a valid file.
    const HexMesh m = make_grid(40, 40, 40);
    const fs::path f = temp("flat.vtu");
    io::write(m, f);
    const HexMesh back = io::read(f);
    EXPECT_EQ(back.hexes, m.hexes);
    EXPECT_EQ(back.block, m.block);
    fs::remove(f);
}

TEST(VtuCompat, HugeDeclaredCountsInATinyFileAreRefused) {
    const fs::path f = temp("liar.vtu");
    io::write(make_grid(2, 2, 2), f);
    std::string bytes;
    {
        std::ifstream in(f, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    const std::string from = "NumberOfPoints=\"27\"", to = "NumberOfPoints=\"2000000000\"";
    const auto at = bytes.find(from);
    ASSERT_NE(at, std::string::npos);
    bytes.replace(at, from.size(), to);
    std::ofstream(f, std::ios::binary) << bytes;
    try {
        io::read(f);
        FAIL() << "read a file that declares 2e9 points";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("declares more points"), std::string::npos)
            << e.what();
    }
    fs::remove(f);
}

// VTK's reader sized the connectivity from the last cell offset and once aborted the process on
// a one-cell ASCII file whose offset said 4e9. hexdual's reader refuses such offsets, and
// offsets that go down, by cell; the same file with its true offsets reads.
std::string one_hex_ascii_vtu(const std::string& offsets) {
    return R"(<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">
  <UnstructuredGrid>
    <Piece NumberOfPoints="8" NumberOfCells="2">
      <Points>
        <DataArray type="Float64" NumberOfComponents="3" format="ascii">
          0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1
        </DataArray>
      </Points>
      <Cells>
        <DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3 4 5 6 7 4 5 6 7</DataArray>
        <DataArray type="Int64" Name="offsets" format="ascii">)" +
           offsets + R"(</DataArray>
        <DataArray type="UInt8" Name="types" format="ascii">12 9</DataArray>
      </Cells>
    </Piece>
  </UnstructuredGrid>
</VTKFile>
)";
}

TEST(VtuCompat, CellOffsetsBeyondTheConnectivityAreRefusedByCell) {
    const fs::path f = temp("offsets.vtu");
    std::ofstream(f) << one_hex_ascii_vtu("8 12");
    const HexMesh good = io::read(f);
    EXPECT_EQ(good.num_hexes(), 1);
    EXPECT_EQ(good.surface_quads.size(), 1u);
    for (const auto& [offsets, words] :
         {std::pair<std::string, std::string>{
              "8 4000000000", "cell 1: its cell offset 4000000000 goes past the 12 values"},
          {"8 400000000000000", "cell 1: its cell offset 400000000000000 goes past the 12 values"},
          {"8 13", "cell 1: its cell offset 13 goes past the 12 values"},
          {"8 4", "cell 1: its cell offset 4 is below the one before it (8)"},
          {"-3 12", "cell 0: its cell offset -3 is below the one before it (0)"}}) {
        std::ofstream(f) << one_hex_ascii_vtu(offsets);
        try {
            io::read(f);
            ADD_FAILURE() << "read offsets " << offsets;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(words), std::string::npos)
                << "offsets " << offsets << ": " << e.what();
        }
    }
    fs::remove(f);
}

// A copy or a write that stopped can leave an ASCII file whose arrays all parse: cut between
// its two cell arrays, the one hex and the quad still read, but the surface id (5) is gone and
// the quad would join an automatic surface. VTK's XML parser refuses such a file; so does
// hexdual's reader, wherever the file stops short of </VTKFile>.
TEST(VtuCompat, AFileCutShortOfItsClosingTagIsRefusedThoughItsArraysRead) {
    std::string whole = one_hex_ascii_vtu("8 12");
    whole.insert(whole.find("    </Piece>"),
                 "      <CellData>\n"
                 "        <DataArray type=\"Int32\" Name=\"block\" format=\"ascii\">7 "
                 "0</DataArray>\n"
                 "        <DataArray type=\"Int32\" Name=\"CellEntityIds\" "
                 "format=\"ascii\">0 5</DataArray>\n"
                 "      </CellData>\n");
    const fs::path f = temp("cut.vtu");
    for (const std::string& end : {std::string("\n"), std::string(""), std::string(" \r\n\n")}) {
        std::ofstream(f, std::ios::binary) << whole.substr(0, whole.rfind('>') + 1) << end;
        const HexMesh m = io::read(f);
        ASSERT_EQ(m.surface_quads.size(), 1u);
        EXPECT_EQ(m.surface_quads[0].surface, 5);
        EXPECT_EQ(m.block, (Array<std::int32_t>{7}));
    }
    for (const char* stop :
         {"<DataArray type=\"Int32\" Name=\"CellEntityIds\"", "      </CellData>", "    </Piece>",
          "  </UnstructuredGrid>", "</VTKFile>", "VTKFile>"}) {
        const std::size_t at = whole.rfind(stop);
        ASSERT_NE(at, std::string::npos) << stop;
        std::ofstream(f, std::ios::binary) << whole.substr(0, at);
        try {
            io::read(f);
            ADD_FAILURE() << "read the file cut before " << stop;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(
                          "not a whole .vtu file: it ends before its closing </VTKFile> tag"),
                      std::string::npos)
                << stop << ": " << e.what();
        }
    }
    fs::remove(f);
}

// Pieces are joined, each with its own point numbering, as VTK's reader joins them; an empty
// piece (parallel writers leave those) adds nothing.
TEST(VtuCompat, PiecesAreJoinedWithTheirOwnPointNumbering) {
    std::string one = one_hex_ascii_vtu("8 12");
    const std::size_t from = one.find("    <Piece"), to = one.find("  </UnstructuredGrid>");
    const std::string piece = one.substr(from, to - from);
    one.insert(to, piece + "    <Piece NumberOfPoints=\"0\" NumberOfCells=\"0\"></Piece>\n");
    const fs::path f = temp("pieces.vtu");
    std::ofstream(f) << one;
    const HexMesh m = io::read(f);
    ASSERT_EQ(m.num_points(), 16);
    ASSERT_EQ(m.num_hexes(), 2);
    ASSERT_EQ(m.surface_quads.size(), 2u);
    for (int k = 0; k < 8; ++k) {
        EXPECT_EQ(m.hexes[1][k], m.hexes[0][k] + 8);
        EXPECT_EQ(m.points[m.hexes[1][k]], m.points[m.hexes[0][k]]);
    }
    EXPECT_EQ(m.surface_quads[1].nodes[0], 12);
    fs::remove(f);
}

// A base64 array cut short, or holding a character that is not base64, is refused by name of
// the problem, never read past its text.
TEST(VtuCompat, DamagedBase64ArraysAreRefused) {
    const HexMesh m = sample();
    const fs::path ours = temp("b64src.vtu");
    io::write(m, ours);
    vtkNew<vtkXMLUnstructuredGridReader> r;
    r->SetFileName(ours.c_str());
    r->Update();
    const fs::path f = temp("b64.vtu");
    vtkNew<vtkXMLUnstructuredGridWriter> w;
    w->SetInputData(r->GetOutput());
    w->SetFileName(f.c_str());
    w->SetCompressorTypeToZLib();
    w->SetDataModeToBinary();
    ASSERT_EQ(w->Write(), 1);
    std::string text;
    {
        std::ifstream in(f, std::ios::binary);
        text.assign(std::istreambuf_iterator<char>(in), {});
    }
    // The Points array's text, from just after its tag to the next '<'.
    const std::size_t tag = text.find("Name=\"Points\"");
    ASSERT_NE(tag, std::string::npos);
    const std::size_t start = text.find('>', tag) + 1;
    const std::size_t end = text.find('<', start);
    const std::size_t first = text.find_first_not_of(" \n", start);
    for (const auto& [damaged, words] : {
             std::pair{text.substr(0, first + (end - first) / 2) + "\n" + text.substr(end),
                       std::string("base64 text ends before")},
             std::pair{text.substr(0, first + 40) + "*" + text.substr(first + 41),
                       std::string("not base64")},
         }) {
        std::ofstream(f, std::ios::binary) << damaged;
        try {
            io::read(f);
            ADD_FAILURE() << "read a damaged base64 array";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
        }
    }
    fs::remove(ours);
    fs::remove(f);
}

TEST(VtuCompat, WedgesAndTetsAreRefusedWithTypeAndCount) {
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    for (int i = 0; i < 12; ++i)
        points->InsertNextPoint(i % 2, (i / 2) % 2, i / 4);
    vtkNew<vtkUnstructuredGrid> g;
    g->SetPoints(points);
    const vtkIdType hex[8] = {0, 1, 3, 2, 4, 5, 7, 6};
    const vtkIdType tet[4] = {4, 5, 6, 8};
    const vtkIdType wedge[6] = {4, 5, 6, 8, 9, 10};
    g->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
    g->InsertNextCell(VTK_TETRA, 4, tet);
    g->InsertNextCell(VTK_TETRA, 4, tet);
    g->InsertNextCell(VTK_WEDGE, 6, wedge);
    const fs::path f = temp("mixed.vtu");
    vtkNew<vtkXMLUnstructuredGridWriter> w;
    w->SetInputData(g);
    w->SetFileName(f.c_str());
    w->SetCompressorTypeToLZ4();
    w->SetDataModeToAppended();
    w->EncodeAppendedDataOff();
    ASSERT_EQ(w->Write(), 1);
    try {
        io::read(f);
        FAIL() << "read a mesh with tets and a wedge";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("2 Tetra"), std::string::npos) << what;
        EXPECT_NE(what.find("1 Wedge"), std::string::npos) << what;
    }
    fs::remove(f);
}

class DanglingId : public ::testing::TestWithParam<bool> {};

// 32-bit connectivity takes the bulk path (ids checked by check_indices), 64-bit the general
// one (ids checked while narrowing): either way the file is refused and the id named.
TEST_P(DanglingId, AHexReferringToAMissingPointIsRefused) {
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    for (int i = 0; i < 8; ++i)
        points->InsertNextPoint(i % 2, (i / 2) % 2, i / 4);
    vtkNew<vtkUnstructuredGrid> g;
    g->SetPoints(points);
    vtkNew<vtkCellArray> cells;
    if (GetParam())
        cells->Use32BitStorage();
    else
        cells->Use64BitStorage();
    const vtkIdType hex[8] = {0, 1, 3, 2, 4, 5, 7, 99};
    cells->InsertNextCell(8, hex);
    g->SetCells(VTK_HEXAHEDRON, cells);
    const fs::path f = temp(GetParam() ? "dangling32.vtu" : "dangling64.vtu");
    vtkNew<vtkXMLUnstructuredGridWriter> w;
    w->SetInputData(g);
    w->SetFileName(f.c_str());
    w->SetCompressorTypeToLZ4();
    w->SetDataModeToAppended();
    w->EncodeAppendedDataOff();
    ASSERT_EQ(w->Write(), 1);
    try {
        io::read(f);
        FAIL() << "read a hex with a dangling point id";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("refers to"), std::string::npos) << what;
        EXPECT_NE(what.find(" 99"), std::string::npos) << what;
    }
    fs::remove(f);
}

INSTANTIATE_TEST_SUITE_P(Widths, DanglingId, ::testing::Bool());
