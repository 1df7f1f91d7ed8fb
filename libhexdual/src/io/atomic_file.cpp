#include "formats.hpp"

#include "hexdual/io.hpp"

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <system_error>
#include <unistd.h>

namespace hexdual::io::detail {

namespace fs = std::filesystem;

namespace {

// The temporary files being written, for the signal handler: plain pointers in lock-free slots,
// so that the handler only loads and unlinks (both async-signal-safe).
std::array<std::atomic<const char*>, 32> temporaries{};

int hold(const char* path) {
    for (std::size_t i = 0; i < temporaries.size(); ++i) {
        const char* none = nullptr;
        if (temporaries[i].compare_exchange_strong(none, path))
            return static_cast<int>(i);
    }
    return -1; // more than 32 outputs at once: these are not cleaned up on a signal
}

void release(int slot) {
    if (slot >= 0)
        temporaries[static_cast<std::size_t>(slot)].store(nullptr);
}

extern "C" void remove_temporaries_and_reraise(int sig) {
    for (auto& t : temporaries)
        if (const char* p = t.load())
            ::unlink(p);
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    ::sigemptyset(&dfl.sa_mask);
    ::sigaction(sig, &dfl, nullptr);
    ::raise(sig);
}

} // namespace

AtomicFile::AtomicFile(const fs::path& target) : target_(target) {
    static std::atomic<unsigned> counter{0};
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::exists(dir, ec))
        throw InputError("cannot write " + target.string() + ": folder " + dir.string() +
                         " does not exist; create it or choose another output path");
    if (!fs::is_directory(dir, ec))
        throw InputError("cannot write " + target.string() + ": " + dir.string() +
                         " is not a folder; choose another output path");
    if (fs::is_directory(target, ec))
        throw InputError("cannot write " + target.string() +
                         ": it is a folder; give a file name with one of the extensions " +
                         supported_extensions());
    std::string name(1, '.');
    name.append(target.stem().string())
        .append(".hexmatch-")
        .append(std::to_string(::getpid()))
        .append("-")
        .append(std::to_string(counter++))
        .append(target.extension().string());
    temp_ = dir / name;
    // Create it now: a folder we may not write to (read-only, no permission, a read-only file
    // system) is found before any work, and the signal handler has a file to remove.
    const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
        const int err = errno;
        throw InputError("cannot write " + target.string() + ": no file can be created in " +
                         dir.string() + " (" + std::strerror(err) +
                         "); choose another output path");
    }
    ::close(fd);
    temp_name_ = temp_.string();
    slot_ = hold(temp_name_.c_str());
}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        std::error_code ec;
        fs::remove(temp_, ec);
    }
    release(slot_);
}

void AtomicFile::commit() {
    std::error_code ec;
    if (!fs::exists(temp_, ec) || fs::file_size(temp_, ec) == 0)
        throw InputError("writing " + target_.string() + " produced no file");
    fs::rename(temp_, target_, ec);
    if (ec)
        throw InputError("cannot move the finished output onto " + target_.string() + ": " +
                         ec.message());
    committed_ = true;
    release(slot_);
    slot_ = -1;
}

} // namespace hexdual::io::detail

namespace hexdual::io {

void check_output(const std::filesystem::path& file) {
    format_of(file);
    const detail::AtomicFile probe(file); // creates its temporary file, and removes it
}

void clean_up_on_signals() {
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
        struct sigaction old {};
        if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL)
            continue; // ignored, or the host application's own
        struct sigaction act {};
        act.sa_handler = detail::remove_temporaries_and_reraise;
        ::sigemptyset(&act.sa_mask);
        ::sigaction(sig, &act, nullptr);
    }
}

} // namespace hexdual::io
