// Atomic output (issue #6): hexmatch killed while it writes leaves the target as it was (or, had
// it finished, the complete new file), never a partial one. SIGTERM also leaves no temporary
// file behind (io::clean_up_on_signals); SIGKILL cannot be caught, so its temporary file may
// remain, but the target is still intact.
#include "hexdual/io.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace hexdual;

namespace {

std::string bytes(const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// The hidden temporary files of outputs named `stem` in `dir`.
std::vector<fs::path> temporaries(const fs::path& dir, const std::string& stem) {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().starts_with("." + stem + ".hexmatch-"))
            out.push_back(e.path());
    return out;
}

struct Outcome {
    bool killed;             // the signal ended the process (rather than its finishing first)
    bool saw_partial_output; // the temporary file had data in it when the signal was sent
};

// Starts `hexmatch convert in out`, waits until its temporary output has data in it, sends
// `sig`, and waits for the process to end.
Outcome convert_and_kill(const fs::path& in, const fs::path& out, int sig) {
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::execl(HEXMATCH_EXE, HEXMATCH_EXE, "convert", in.c_str(), out.c_str(),
                static_cast<char*>(nullptr));
        ::_exit(127);
    }
    bool partial = false;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!partial && std::chrono::steady_clock::now() < give_up) {
        for (const auto& t : temporaries(out.parent_path(), out.stem().string())) {
            std::error_code ec;
            if (fs::file_size(t, ec) > 0 && !ec)
                partial = true;
        }
        int status = 0;
        if (!partial && ::waitpid(pid, &status, WNOHANG) == pid)
            return {false, false}; // finished before we saw it writing
        if (!partial)
            std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    ::kill(pid, sig);
    int status = 0;
    ::waitpid(pid, &status, 0);
    return {WIFSIGNALED(status) && WTERMSIG(status) == sig, partial};
}

class AtomicOutput : public ::testing::Test {
protected:
    fs::path dir = fs::temp_directory_path() / ("hexmatch-atomic-" + std::to_string(::getpid()));
    fs::path in = dir / "in.vtu", out = dir / "out.msh";
    std::string old_bytes;
    Index new_hexes = 0;

    void SetUp() override {
        fs::create_directories(dir);
        const HexMesh big = make_grid(64, 64, 64); // a .msh of some 20 MB: it takes a while
        new_hexes = big.num_hexes();
        io::write(big, in);
        io::write(make_grid(2, 2, 2), out); // the analyst's old result
        old_bytes = bytes(out);
    }
    void TearDown() override { fs::remove_all(dir); }

    // The target is the old file byte for byte, or the whole new mesh.
    void expect_old_or_new() const {
        const std::string now = bytes(out);
        if (now == old_bytes)
            return;
        const HexMesh m = io::read(out);
        EXPECT_EQ(m.num_hexes(), new_hexes) << "the target is neither the old file nor the new";
    }
};

TEST_F(AtomicOutput, SigtermMidWriteLeavesTheOldFileAndNoTemporary) {
    const Outcome o = convert_and_kill(in, out, SIGTERM);
    ASSERT_TRUE(o.saw_partial_output) << "the write was never seen in progress";
    EXPECT_TRUE(o.killed);
    EXPECT_EQ(bytes(out), old_bytes); // killed before the rename: the old file, untouched
    EXPECT_TRUE(temporaries(dir, "out").empty()) << "a temporary file was left behind";
}

TEST_F(AtomicOutput, SigintMidWriteLeavesTheOldFileAndNoTemporary) {
    const Outcome o = convert_and_kill(in, out, SIGINT);
    ASSERT_TRUE(o.saw_partial_output);
    EXPECT_TRUE(o.killed);
    EXPECT_EQ(bytes(out), old_bytes);
    EXPECT_TRUE(temporaries(dir, "out").empty());
}

TEST_F(AtomicOutput, SigkillMidWriteLeavesTheOldFileIntact) {
    const Outcome o = convert_and_kill(in, out, SIGKILL);
    ASSERT_TRUE(o.saw_partial_output);
    EXPECT_TRUE(o.killed);
    expect_old_or_new();
    EXPECT_EQ(bytes(out), old_bytes);
}

// Without a signal the new file replaces the old one completely, and nothing else remains.
TEST_F(AtomicOutput, AnUninterruptedWriteReplacesTheFileWhole) {
    ASSERT_EQ(std::system((std::string(HEXMATCH_EXE) + " convert " + in.string() + " " +
                           out.string() + " > /dev/null 2>&1")
                              .c_str()),
              0);
    EXPECT_EQ(io::read(out).num_hexes(), new_hexes);
    EXPECT_TRUE(temporaries(dir, "out").empty());
}

} // namespace
