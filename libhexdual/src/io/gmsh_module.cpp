// .msh through libhexdual_io_gmsh.so, loaded on first use (formats.hpp says why): from the
// folder libhexdual_io.so itself was loaded from, where the build and the install put both, or
// else by the dynamic linker's search (LD_LIBRARY_PATH, the runpath).
#include "formats.hpp"

#ifndef HEXDUAL_IO_GMSH_BUILTIN

#include <dlfcn.h>

#include <string>

namespace hexdual::io::detail {

namespace {

constexpr const char* module_file = "libhexdual_io_gmsh.so";

// Something of this library's own, whose address dladdr() turns into its file's path.
const char anchor = 0;

const MshModule& msh_module() {
    // Loaded once (a thread-safe static); when it fails, the next call tries again.
    static const MshModule& module = [] {
        std::string tried;
        void* handle = nullptr;
        Dl_info self{};
        if (dladdr(&anchor, &self) != 0 && self.dli_fname) {
            const auto path = std::filesystem::path(self.dli_fname).parent_path() / module_file;
            handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
            if (!handle) {
                const char* e = dlerror();
                tried = path.string() + ": " + (e ? e : "cannot be loaded") + "; ";
            }
        }
        if (!handle) {
            handle = dlopen(module_file, RTLD_NOW | RTLD_LOCAL);
            if (!handle) {
                const char* e = dlerror();
                tried += e ? e : module_file;
            }
        }
        if (!handle)
            throw InputError(std::string(".msh files are read and written by ") + module_file +
                             ", which could not be loaded (" + tried +
                             "). It is built and installed next to libhexdual_io.so; reinstall "
                             "hexmatch, or convert the mesh to .vtu or .exo with Gmsh");
        using Entry = const MshModule* (*)();
        auto entry = reinterpret_cast<Entry>(dlsym(handle, "hexdual_io_gmsh_module"));
        if (!entry)
            throw InputError(std::string(module_file) +
                             " is not hexmatch's Gmsh module (it has no "
                             "hexdual_io_gmsh_module); reinstall hexmatch");
        // (Never unloaded: Gmsh keeps global state until the process ends.)
        return *entry();
    }();
    return module;
}

} // namespace

HexMesh read_msh(const std::filesystem::path& file, ReadReport& report) {
    return msh_module().read(file, report);
}

void write_msh(const HexMesh& mesh, const std::filesystem::path& file, double version) {
    msh_module().write(mesh, file, version);
}

} // namespace hexdual::io::detail

#endif
