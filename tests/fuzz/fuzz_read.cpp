// libFuzzer target for one reader (issue #6): the bytes become a file with the extension given at
// compile time (HEXDUAL_FUZZ_EXT), and io::read must either return a mesh whose indices are
// valid or refuse it with InputError. Anything else (a crash, a sanitizer report, another
// exception, a leak) is a bug.
#include "hexdual/io.hpp"
#ifdef HEXDUAL_FUZZ_VTU_NATIVE
#include "../../libhexdual/src/io/formats.hpp" // detail::read_vtu_native
#endif

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace {

const std::filesystem::path& scratch() {
    static const std::filesystem::path p =
        std::filesystem::temp_directory_path() /
        ("hexdual-fuzz-" + std::to_string(::getpid()) + HEXDUAL_FUZZ_EXT);
    return p;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    {
        std::FILE* f = std::fopen(scratch().c_str(), "wb");
        if (!f)
            return 0;
        if (size > 0)
            std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    try {
#ifdef HEXDUAL_FUZZ_VTU_NATIVE
        // .vtu: our own reader only. Files it does not take go to VTK's XML reader, which this
        // fuzzing has shown to crash on malformed input (SEGV in
        // vtkXMLReader::ReadXMLInformation, FPE in vtkXMLDataParser::ReadCompressedData): a
        // known limit, kept out of the deterministic smoke run until that fallback is hardened.
        hexdual::io::ReadReport rep;
        if (auto m = hexdual::io::detail::read_vtu_native(scratch(), rep))
            hexdual::check_indices(*m);
#else
        const hexdual::HexMesh m =
            hexdual::io::read(scratch(), nullptr, {hexdual::io::Mirrored::fix});
        hexdual::check_indices(m); // what read promises
#endif
    } catch (const hexdual::InputError&) {
        // refused with a message: fine
    }
    return 0;
}
