// Writing .msh, and Exodus II, through libhexdual_io_gmsh.so and libhexdual_io_exodus.so, each
// loaded on first use (formats.hpp says why): from the folder libhexdual_io.so itself was loaded
// from, where the build and the install put all three, or else by the dynamic linker's search
// (LD_LIBRARY_PATH, the runpath). Static libraries have both built in
// (HEXDUAL_IO_MODULES_BUILTIN): the same tables, taken directly.
#include "formats.hpp"

#ifndef HEXDUAL_IO_MODULES_BUILTIN
#include <dlfcn.h>

#include <string>
#endif

namespace hexdual::io::detail {

namespace {

#ifdef HEXDUAL_IO_MODULES_BUILTIN
const MshModule& msh_module() {
    return *hexdual_io_gmsh_module();
}

const ExodusModule& exodus_module() {
    return *hexdual_io_exodus_module();
}
#else

// Something of this library's own, whose address dladdr() turns into its file's path.
const char anchor = 0;

// The table module `file` exports as `entry` (a C function returning a pointer to it). Throws
// InputError, saying what needs it (`what`) and what was tried, if it cannot be loaded.
// (Never unloaded: Gmsh keeps global state until the process ends.)
template <class Table>
const Table& load(const char* file, const char* entry, const char* what) {
    std::string tried;
    void* handle = nullptr;
    Dl_info self{};
    if (dladdr(&anchor, &self) != 0 && self.dli_fname) {
        const auto path = std::filesystem::path(self.dli_fname).parent_path() / file;
        handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* e = dlerror();
            tried = path.string() + ": " + (e ? e : "cannot be loaded") + "; ";
        }
    }
    if (!handle) {
        handle = dlopen(file, RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* e = dlerror();
            tried += e ? e : file;
        }
    }
    if (!handle)
        throw InputError(std::string(what) + " by " + file + ", which could not be loaded (" +
                         tried +
                         "). It is built and installed next to libhexdual_io.so; reinstall "
                         "hexmatch, or use another format (hexmatch convert)");
    using Entry = const Table* (*)();
    auto get = reinterpret_cast<Entry>(dlsym(handle, entry));
    if (!get)
        throw InputError(std::string(file) + " is not one of hexmatch's modules (it has no " +
                         entry + "); reinstall hexmatch");
    return *get();
}

// Each loaded once (a thread-safe static); when loading fails, the next call tries again.
const MshModule& msh_module() {
    static const MshModule& m = load<MshModule>("libhexdual_io_gmsh.so", "hexdual_io_gmsh_module",
                                                ".msh files are written");
    return m;
}

const ExodusModule& exodus_module() {
    static const ExodusModule& m =
        load<ExodusModule>("libhexdual_io_exodus.so", "hexdual_io_exodus_module",
                           "Exodus II files are read and written");
    return m;
}
#endif

} // namespace

void write_msh(const HexMesh& mesh, const std::filesystem::path& file, double version,
               const MidEdgeNodes* mid) {
    msh_module().write(mesh, file, version, mid);
}

HexMesh read_exodus(const std::filesystem::path& file, ReadReport& report) {
    return exodus_module().read(file, report);
}

void write_exodus(const HexMesh& mesh, const std::filesystem::path& file, const MidEdgeNodes* mid) {
    exodus_module().write(mesh, file, mid);
}

} // namespace hexdual::io::detail
