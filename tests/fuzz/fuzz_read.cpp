// libFuzzer target for one reader (issue #6): the bytes become a file with the extension given at
// compile time (HEXDUAL_FUZZ_EXT), and io::read must either return a mesh whose indices are
// valid or refuse it with InputError. Anything else (a crash, a sanitizer report, another
// exception, a leak) is a bug.
#include "hexdual/io.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <unistd.h>

namespace {

const std::filesystem::path& scratch() {
    static const std::filesystem::path p =
        std::filesystem::temp_directory_path() /
        ("hexdual-fuzz-" + std::to_string(::getpid()) + HEXDUAL_FUZZ_EXT);
    return p;
}

// The scratch file goes when the input is done, so that a run leaves nothing in the temporary
// directory (each fuzzing process had left one file there).
struct RemoveScratch {
    ~RemoveScratch() {
        std::error_code ignored;
        std::filesystem::remove(scratch(), ignored);
    }
};

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const RemoveScratch remove_when_done;
    {
        std::FILE* f = std::fopen(scratch().c_str(), "wb");
        if (!f)
            return 0;
        if (size > 0)
            std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    try {
        // (quadratic hexes taken on their corners: the renumbering after it is fuzzed too)
        const hexdual::HexMesh m = hexdual::io::read(
            scratch(), nullptr, {hexdual::io::Mirrored::fix, hexdual::io::Quadratic::corners});
        hexdual::check_indices(m); // what read promises
    } catch (const hexdual::InputError&) {
        // refused with a message: fine
    }
    return 0;
}
