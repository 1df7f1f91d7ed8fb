// Damaged files never crash a reader: each of many randomly corrupted copies of a valid file,
// in every format, either reads into a mesh whose indices are valid or is refused with an
// InputError. (Seeded, so a failure names a repeatable case; issue #6 adds real fuzzing.)
#include "hexdual/io.hpp"

#include "meshes.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

using namespace hexdual;
namespace fs = std::filesystem;

class CorruptFile : public ::testing::TestWithParam<std::string> {};

TEST_P(CorruptFile, IsReadOrRefusedNeverACrash) {
    const std::string ext = GetParam();
    const fs::path dir =
        fs::temp_directory_path() / ("hexdual-corrupt-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    HexMesh m = make_grid(3, 3, 2);
    test::perturb(m, 0.1, 3);
    const fs::path good = dir / ("good" + ext);
    io::write(m, good);
    std::string bytes;
    {
        std::ifstream in(good, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    std::mt19937 rng(1234);
    int refused = 0, read = 0;
    for (int trial = 0; trial < 150; ++trial) {
        std::string bad = bytes;
        std::uniform_int_distribution<std::size_t> pos(0, bad.size() - 1);
        const int flips = 1 + trial % 8;
        for (int k = 0; k < flips; ++k)
            bad[pos(rng)] = static_cast<char>(rng() & 0xff);
        const fs::path f = dir / ("bad" + ext);
        std::ofstream(f, std::ios::binary) << bad;
        try {
            const HexMesh r = io::read(f);
            check_indices(r);
            ++read;
        } catch (const InputError&) {
            ++refused;
        }
    }
    EXPECT_EQ(read + refused, 150);
    fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Formats, CorruptFile, ::testing::Values(".vtu", ".vtk", ".msh", ".exo"),
                         [](const auto& p) { return p.param.substr(1); });
