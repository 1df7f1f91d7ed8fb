#include <hexdual/dual.hpp>
#include <hexdual/mesh.hpp>

#include <cstdio>

// Prints the sheet count of a 2x3x4 grid: 9 by the paper's definition.
int main() {
    const hexdual::HexMesh mesh = hexdual::make_grid(2, 3, 4);
    const hexdual::Topology topo(mesh);
    const auto sheets = hexdual::all_sheets(topo);
    std::printf("sheets %d\n", sheets.count);
    return sheets.count == 9 ? 0 : 1;
}
