// Every input with which fuzzing once crashed a reader (tests/fuzz/regressions/FORMAT/) is read
// again in the ordinary test suite, under the release and the sanitizer builds alike: it must be
// refused with InputError, or read into a mesh whose indices are valid. Never a crash. (An input
// named ...-whole is a fuzzer's input that was cut short, padded with the zeros netCDF read in
// place of the missing bytes: cut short, it is now refused before the code it once crashed.)
#include "hexdual/io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
using namespace hexdual;

namespace {

const fs::path regressions = fs::path(HEXDUAL_RESOURCES).parent_path() / "tests/fuzz/regressions";

TEST(FuzzRegressions, EveryCrashInputIsReadOrRefused) {
    int replayed = 0;
    // Folder (fuzz target) and the extension its inputs are read as.
    for (const auto& [target, ext] : std::vector<std::pair<std::string, std::string>>{
             {"vtk", "vtk"}, {"vtu", "vtu"}, {"vtu_vtk", "vtu"}, {"msh", "msh"}, {"exo", "exo"}}) {
        if (!fs::is_directory(regressions / target))
            continue;
        for (const auto& e : fs::directory_iterator(regressions / target)) {
            // The reader goes by extension; the fuzzer's file names have none.
            const fs::path f = fs::temp_directory_path() /
                               ("hexdual-regression-" + std::to_string(::getpid()) + "." + ext);
            fs::copy_file(e.path(), f, fs::copy_options::overwrite_existing);
            try {
                const HexMesh m = io::read(f, nullptr, {io::Mirrored::fix});
                check_indices(m);
            } catch (const InputError&) {
            }
            fs::remove(f);
            ++replayed;
        }
    }
    EXPECT_GE(replayed, 29); // the inputs of the crashes fixed so far are all still here
}

} // namespace
