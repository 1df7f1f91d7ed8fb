#include "formats.hpp"

#include <atomic>
#include <system_error>
#include <unistd.h>

namespace hexdual::io::detail {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(const fs::path& target) : target_(target) {
    static std::atomic<unsigned> counter{0};
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw InputError("cannot write " + target.string() + ": folder " + dir.string() +
                         " does not exist; create it or choose another output path");
    if (::access(dir.c_str(), W_OK) != 0)
        throw InputError("cannot write " + target.string() + ": folder " + dir.string() +
                         " is not writable; choose another output path");
    std::string name(1, '.');
    name.append(target.stem().string())
        .append(".hexmatch-")
        .append(std::to_string(::getpid()))
        .append("-")
        .append(std::to_string(counter++))
        .append(target.extension().string());
    temp_ = dir / name;
}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        std::error_code ec;
        fs::remove(temp_, ec);
    }
}

void AtomicFile::commit() {
    std::error_code ec;
    if (!fs::exists(temp_, ec))
        throw InputError("writing " + target_.string() + " produced no file");
    fs::rename(temp_, target_, ec);
    if (ec)
        throw InputError("cannot move the finished output onto " + target_.string() + ": " +
                         ec.message());
    committed_ = true;
}

} // namespace hexdual::io::detail
