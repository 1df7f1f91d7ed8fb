// Reading and writing hex meshes, chosen by file extension: .vtu and .vtk (VTK), .msh (Gmsh 2.2
// and 4.1, through the Gmsh API), .exo and .e (Exodus II: element blocks and side sets).
// Every reader rejects what is not an all-hex mesh with InputError naming the file and the
// problem; every writer writes a temporary file next to the target and renames it, so the
// target holds either its old content or the complete new one.
#pragma once

#include "hexdual/mesh.hpp"

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace hexdual::io {

enum class Format { vtu, vtk, msh, exodus };

// InputError for an extension none of the formats uses.
Format format_of(const std::filesystem::path& file);
const char* supported_extensions(); // for messages and --help

struct ReadReport {
    std::vector<Index> reoriented_hexes; // mirrored hexes flipped to positive orientation
    std::vector<std::string> warnings;   // e.g. lower-dimensional cells that were skipped
    // Quadratic hexes (20 or 27 nodes) by type name as the format calls it, and their count:
    // read on their corner nodes (see ReadOptions::quadratic).
    std::map<std::string, long long> quadratic_hexes;
    // Read with Quadratic::corners: the mid-edge nodes of those hexes that lie off the middle
    // of their edge (by more than 1e-6 of its length: a curved edge), by their corners.
    // positions. Given back to WriteOptions::curved, a 20-node write puts them where they were.
    CurvedEdges curved_edges;
};

// Mirrored hexes: all eight corner Jacobians negative, i.e. the file lists the corners in the
// opposite order. `refuse` throws InputError naming them; `fix` reverses their corner order and
// lists them in ReadReport::reoriented_hexes; `keep` leaves them as they are (for inspection:
// `hexmatch info` reports them).
enum class Mirrored { refuse, fix, keep };

// Quadratic hexes (20 or 27 nodes: Gmsh's Hexahedron 20/27, VTK's QuadraticHexahedron and
// TriQuadraticHexahedron, Exodus HEX20/HEX27) and quadratic quads. `refuse` throws InputError
// naming them; `corners` reads each as the linear hex (quad) of its eight (four) corner nodes,
// which every format lists first, and drops the nodes no hex uses then (the mid-edge, mid-face
// and centre nodes), numbering the others on in their order. A warning says so.
enum class Quadratic { refuse, corners };

struct ReadOptions {
    Mirrored mirrored = Mirrored::refuse;
    Quadratic quadratic = Quadratic::refuse;
};

// The compressed .vtu blocks of a mesh, made ahead of writing another mesh that begins as this
// one does: the merged mesh of a match, in which the side that may not change comes first, its
// nodes and hexes as they were. Compressing is most of what writing a large .vtu costs; made on
// another thread while the match runs, the write then compresses only the rest. write() takes a
// block made ahead only where the mesh it writes has the very bytes it was made from (compared
// byte for byte), so the file is the same as without it. It refers to `mesh`'s arrays: the mesh
// must outlive it, unchanged.
class WriteAhead {
public:
    explicit WriteAhead(const HexMesh& mesh);
    ~WriteAhead();
    WriteAhead(const WriteAhead&) = delete;
    WriteAhead& operator=(const WriteAhead&) = delete;

    std::size_t blocks() const;       // blocks made
    std::size_t blocks_taken() const; // by the writes so far

    struct Impl;
    const Impl& impl() const { return *impl_; }

private:
    std::unique_ptr<Impl> impl_;
};

struct WriteOptions {
    double msh_version = 4.1; // 2.2 or 4.1
    // .vtu only: blocks compressed ahead (other formats ignore it).
    const WriteAhead* ahead = nullptr;
    // Second-order elements: 20-node hexes and 8-node surface quads (VTK's
    // QuadraticHexahedron and QuadraticQuad, Gmsh's Hexahedron 20 and Quadrilateral 8, Exodus
    // HEX20), each edge's node at its middle (mid_edge_nodes): the corners are the mesh's
    // nodes, with their ids, and the mid-edge nodes follow them.
    bool quadratic = false;
    // With `quadratic`: the curved edges of the quadratic meshes read (ReadReport::curved_edges),
    // whose nodes go back where they were on every edge whose corners are still where they were.
    const CurvedEdges* curved = nullptr;
};

// InputError unless `file` could be written: a known extension, an existing folder in which a
// file can be created. Tools call it before long work, so that a bad output path is found first.
void check_output(const std::filesystem::path& file);

// Installs handlers for SIGINT, SIGTERM and SIGHUP (where none is installed) that delete the
// temporary files of outputs still being written, then let the signal end the process as it
// would have: an interrupted write leaves the target as it was and nothing else behind. The
// hexmatch tool calls it; a host application with its own handlers need not. (SIGKILL cannot be
// caught: the target is still intact, but a hidden ".NAME.hexmatch-PID-N" file may remain.)
void clean_up_on_signals();

// What a write did beyond writing the mesh as it is.
struct WriteReport {
    std::size_t mid_edge_nodes = 0; // with WriteOptions::quadratic
    // Curved nodes (WriteOptions::curved) put at the middle of their edge: kept, they would
    // have folded a hex (MidEdgeNodes::straightened).
    std::size_t straightened = 0;
};

HexMesh read(const std::filesystem::path& file, ReadReport* report = nullptr,
             const ReadOptions& options = {});
WriteReport write(const HexMesh& mesh, const std::filesystem::path& file,
                  const WriteOptions& options = {});
// Writes one mesh in two parts: first's nodes, hexes and blocks, then rest's, whose node ids
// count on from first's (a node of first keeps its id); the surface quads and the names are
// rest's. The file is that of write(joined mesh): a .vtu is written from both as they are, any
// other format from a joined copy. (A match's result that leaves its kept side out,
// MatchOptions::copy_kept_side, is written so: io::write(*r.left_out, r.mesh, ...).)
WriteReport write(const HexMesh& first, const HexMesh& rest, const std::filesystem::path& file,
                  const WriteOptions& options = {});

} // namespace hexdual::io
