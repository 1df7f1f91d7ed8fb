// Running the hexmatch executable as a user does: exit code and output, in a scratch directory.
#pragma once

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

struct Result {
    int code;
    std::string out; // stdout and stderr together
};

Result run_shell(const std::string& cmd) {
    FILE* p = ::popen(cmd.c_str(), "r");
    std::string out;
    std::array<char, 4096> buf;
    while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p))
        out.append(buf.data(), n);
    const int status = ::pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// hexmatch with stdout and stderr together, or with stdout alone.
Result run(const std::string& args) {
    return run_shell(std::string(HEXMATCH_EXE) + " " + args + " 2>&1");
}
[[maybe_unused]] Result run_stdout(const std::string& args) {
    return run_shell(std::string(HEXMATCH_EXE) + " " + args + " 2>/dev/null");
}

struct Dir {
    fs::path path = fs::temp_directory_path() / ("hexmatch-cli-" + std::to_string(::getpid()));
    Dir() { fs::create_directories(path); }
    ~Dir() { fs::remove_all(path); }
    std::string operator/(const std::string& n) const { return (path / n).string(); }
};

} // namespace
