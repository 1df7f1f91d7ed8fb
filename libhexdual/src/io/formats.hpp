// Internal: one reader and writer per format. Readers fill a HexMesh in file order and throw
// InputError (without the file name, which io::read adds); writers write exactly `file`.
#pragma once

#include "hexdual/io.hpp"

#include <optional>

namespace hexdual::io::detail {

HexMesh read_vtk(const std::filesystem::path& file, Format format, ReadReport& report);
void write_vtk(const HexMesh& mesh, const std::filesystem::path& file, Format format);

// The native .vtu path (vtu_native.cpp): nullopt when the file's layout is not one it reads.
std::optional<HexMesh> read_vtu_native(const std::filesystem::path& file, ReadReport& report);
void write_vtu_native(const HexMesh& mesh, const std::filesystem::path& file);

HexMesh read_msh(const std::filesystem::path& file, ReadReport& report);
void write_msh(const HexMesh& mesh, const std::filesystem::path& file, double version);

HexMesh read_exodus(const std::filesystem::path& file, ReadReport& report);
void write_exodus(const HexMesh& mesh, const std::filesystem::path& file);

// A temporary path in the folder of `target`, with the same extension (writers choose their
// format by it), removed on destruction unless commit() renamed it onto the target.
class AtomicFile {
public:
    explicit AtomicFile(const std::filesystem::path& target);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;
    const std::filesystem::path& temp() const { return temp_; }
    void commit();

private:
    std::filesystem::path target_, temp_;
    bool committed_ = false;
};

std::string vtk_cell_name(int vtk_type);

} // namespace hexdual::io::detail
