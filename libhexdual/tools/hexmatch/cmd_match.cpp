// hexmatch match: make a non-conforming interface conforming (paper Section 4).
#include "commands.hpp"

#include "hexdual/io.hpp"
#include "hexdual/match.hpp"
#include "hexdual/match_report.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <unistd.h>

namespace hexmatch {

using namespace hexdual;

namespace {

struct MatchArgs {
    std::vector<std::string> inputs;
    std::string out, report, modify = "both", surface_a, surface_b;
    int depth = 2, max_depth = 0, max_operations = 0;
    double delta = 0, gamma = 0, beta = 0, acceptable_quality = 0.3;
    std::int32_t block_a = -1, block_b = -1;
    bool no_smooth = false, quiet = false, no_retry = false;
    InputOptions input;
    OutputOptions output;
};

// The report, like a mesh, goes to a temporary file next to the target, renamed when complete.
void write_text(const std::string& file, const std::string& text) {
    const std::filesystem::path target(file);
    std::filesystem::path tmp = target;
    tmp += ".tmp" + std::to_string(::getpid());
    {
        std::ofstream os(tmp);
        os << text;
        os.close();
        if (!os.good()) {
            std::error_code ec;
            std::filesystem::remove(tmp, ec);
            throw InputError("cannot write the report to " + file +
                             ": check that its folder exists and is writable");
        }
    }
    std::filesystem::rename(tmp, target);
}

// Whether the report could be written, before the work rather than after it.
void check_report_path(const std::string& file) {
    write_text(file + ".probe", "");
    std::error_code ec;
    std::filesystem::remove(file + ".probe", ec);
}

class ProgressBar {
public:
    explicit ProgressBar(bool on) : on_(on) {}
    ~ProgressBar() { finish(); }
    void operator()(const std::string& step, double f) {
        if (!on_)
            return;
        const int width = 30, fill = static_cast<int>(f * width + 0.5);
        std::cerr << "\r  [" << std::string(fill, '#') << std::string(width - fill, ' ') << "] "
                  << std::setw(3) << static_cast<int>(100 * f) << " %  " << std::left
                  << std::setw(36) << step << std::right << std::flush;
        shown_ = true;
    }
    void finish() {
        if (shown_)
            std::cerr << "\r" << std::string(80, ' ') << "\r" << std::flush;
        shown_ = false;
    }

private:
    bool on_, shown_ = false;
};

int run(const MatchArgs& args) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    std::vector<std::pair<std::string, double>> seconds;
    auto lap = [&, t = t0](const std::string& step) mutable {
        const auto now = Clock::now();
        seconds.emplace_back(step, std::chrono::duration<double>(now - t).count());
        t = now;
    };
    const bool blocks = args.block_a >= 0 || args.block_b >= 0;
    if (blocks && (args.block_a < 0 || args.block_b < 0 || args.inputs.size() != 1))
        throw InputError("two blocks of one file take one MODEL and both --block-a and "
                         "--block-b: hexmatch match MODEL --block-a ID --block-b ID -o OUT");
    if (!blocks && args.inputs.size() != 2)
        throw InputError("give two meshes A and B (hexmatch match A B -o OUT), or one model "
                         "with --block-a and --block-b");

    MatchOptions o;
    o.modify = args.modify == "a" ? Modify::a : args.modify == "b" ? Modify::b : Modify::both;
    o.depth = args.depth;
    o.max_depth = args.no_retry ? args.depth : args.max_depth;
    o.one_side_on_failure = !args.no_retry;
    o.relax_gamma_on_failure = !args.no_retry;
    o.stop_fruitless_dice_on_failure = !args.no_retry;
    o.acceptable_quality = args.acceptable_quality;
    o.delta = args.delta;
    o.gamma = args.gamma;
    o.beta = args.beta;
    o.surface_a = args.surface_a;
    o.surface_b = args.surface_b;
    o.smooth = !args.no_smooth;
    o.max_operations = args.max_operations;
    ProgressBar bar(!args.quiet && ::isatty(2));
    o.progress = [&bar](const std::string& step, double f) { bar(step, f); };

    io::check_output(args.out); // a bad output path is found before the work, not after
    if (!args.report.empty())
        check_report_path(args.report);
    // (A quadratic input's curved edges, for a 20-node write: one set per side, read at once.)
    CurvedEdges curved_a, curved_b;
    auto read = [&](const std::string& f, CurvedEdges* curved) {
        return read_input(f, args.input, args.output.quadratic ? curved : nullptr);
    };
    MatchResult result;
    std::string label;
    HexMesh a, b; // (kept to the end: `ahead` refers to one of them)
    std::future<std::unique_ptr<io::WriteAhead>> ahead;
    // Which files A and B are, for the library's messages (which say A and B).
    auto sides = [&]() -> std::string {
        if (blocks)
            return " (A is block " + std::to_string(args.block_a) + ", B block " +
                   std::to_string(args.block_b) + " of " + args.inputs[0] + ")";
        return " (A is " + args.inputs[0] + ", B " + args.inputs[1] + ")";
    };
    auto match = [&](auto&& call) {
        try {
            result = call();
        } catch (const MatchError&) {
            throw;
        } catch (const InputError& e) {
            const std::string what = e.what();
            throw InputError(what + sides());
        }
    };
    try {
        if (blocks) {
            const HexMesh model = read(args.inputs[0], &curved_a);
            lap("read");
            label = args.inputs[0] + " blocks " + std::to_string(args.block_a) + " + " +
                    std::to_string(args.block_b);
            match([&] { return match_blocks(model, args.block_a, args.block_b, o); });
        } else {
            // Both at once, B on another thread, which then does what matching does with B
            // alone while A is still being read (B is mostly the smaller). (If both fail, A's
            // error is the one given: the future waits for B's read before A's exception leaves
            // this block; and prepare_b() throws nothing, match_interface() raises its errors.)
            auto read_b = std::async(std::launch::async, [&] {
                b = read(args.inputs[1], &curved_b);
                return prepare_b(b, o);
            });
            a = read(args.inputs[0], &curved_a);
            PreparedSide b_ready = read_b.get();
            lap("read");
            label = args.inputs[0] + " + " + args.inputs[1];
            // The side that may not change comes first in the output, as it was read: its
            // blocks of a .vtu are compressed on another thread while the match runs.
            // Then it is not copied into the result either: the write joins it to the rest.
            // (Not for 20-node hexes, which are written from one joined mesh.)
            if (o.modify != Modify::both && io::format_of(args.out) == io::Format::vtu &&
                !args.output.quadratic) {
                ahead = std::async(std::launch::async, [fixed = o.modify == Modify::a ? &b : &a] {
                    return std::make_unique<io::WriteAhead>(*fixed);
                });
                o.copy_kept_side = false;
            }
            match([&] { return match_interface(a, b, o, std::move(b_ready)); });
        }
    } catch (const MatchError& e) {
        bar.finish();
        const MatchReport& r = e.report();
        std::cerr << "hexmatch match: " << failure_text(e, sides());
        if (!args.report.empty())
            write_text(args.report,
                       report_json(r, e.operations(), seconds,
                                   std::chrono::duration<double>(Clock::now() - t0).count()) +
                           "\n");
        return Exit::cannot_match;
    }
    lap("match");
    for (const auto& s : result.report.seconds)
        seconds.emplace_back("match/" + s.first, s.second);
    bar("writing " + args.out, 1);
    // The inputs are not needed any more, but for the side whose blocks were compressed ahead
    // (the write compares their bytes): the others go before the write makes its buffers.
    if (!ahead.valid())
        a = b = HexMesh{};
    else
        (o.modify == Modify::a ? a : b) = HexMesh{};
    const auto made_ahead = ahead.valid() ? ahead.get() : nullptr;
    curved_a.merge(curved_b);
    const io::WriteOptions w = write_options(args.output, made_ahead.get(), &curved_a);
    note_straightened(result.left_out ? io::write(*result.left_out, result.mesh, args.out, w)
                                      : io::write(result.mesh, args.out, w));
    lap("write");
    bar.finish();
    const double total = std::chrono::duration<double>(Clock::now() - t0).count();
    const MatchReport& r = result.report;
    if (!args.report.empty())
        write_text(args.report, report_json(r, result.operations, seconds, total) + "\n");
    if (!args.quiet) {
        auto& os = std::cout;
        os << "hexmatch match: " << label << " -> " << args.out << " (modify "
           << modify_name(r.modify) << ", depth " << r.depth
           << (r.attempts.size() > 1
                   ? ", attempt " + std::to_string(r.attempts.size()) + ": see below"
                   : "")
           << (args.output.quadratic ? "; written with 20-node hexes" : "") << ")\n";
        os << report_text(r);
        os << "\n  time " << std::setprecision(3) << total << " s:";
        for (const auto& [name, s] : seconds)
            os << " " << name << " " << std::setprecision(2) << s << ";";
        os << "\n";
    }
    return Exit::ok;
}

} // namespace

Action add_match(CLI::App& app) {
    auto args = std::make_shared<MatchArgs>();
    // (The short description is what `hexmatch --help` lists; the long one ends `match --help`.)
    auto* cmd = app.add_subcommand(
        "match", "Make the non-conforming interface between two hex meshes conforming (paper "
                 "Section 4) and merge them into one all-hex mesh");
    const std::string about =
        "Mesh matching (Staten, Shepherd, Shimada): the quads of the two touching surfaces are "
        "made identical by changing the hex topology next to them (dicing, pillowing, sheet "
        "extraction, column collapse, sheet "
        "inflation); the two meshes are then merged into one all-hex mesh, each hex keeping its "
        "block id, and the changed layers are smoothed without lowering the worst hex. A table "
        "of elements and minimum scaled Jacobian before and after is printed (--report: JSON).\n\n"
        "The interface surfaces are found automatically (the boundary surfaces of A and B that "
        "lie on each other within --beta) unless named with --surface-a and --surface-b. "
        "Tolerances default to fractions of the interface's mean edge length h: delta 0.2 h, "
        "gamma 0.75 h, beta 0.1 h (on a curved interface, if that is too tight, the sum of the "
        "two surfaces' sags: flat quads cut across a curve).\n\n"
        "The changes start within --depth layers of the interface (smoothing and local "
        "extractions reach 3 more), and the rest of each mesh is copied as it is. When chords are "
        "left unpaired, or the result's minimum scaled Jacobian is below --acceptable-quality, "
        "matching starts again from the inputs: with one side changing (a paved one against a "
        "mapped one; between alike faces, the one with more chords), then deeper (--depth "
        "doubled up to --max-depth; by default until the side that changes is changed through "
        "all its layers), then, unless --gamma is given, with looser pairings (two to four "
        "times gamma). The best result is kept; the report lists every attempt, and when none "
        "matches, the unpaired chords of the closest. --no-retry makes exactly one attempt. "
        "A paved face against a mapped one is matched well only so, changed through (README: "
        "'Matching an interface' explains every attempt).\n\n"
        "A side that may not change (--modify) comes first in the output, exactly as it was: "
        "its nodes and hexes keep their numbers (with --modify both, A comes first). The "
        "second side's block and surface ids are shifted if they collide with the first's.";
    cmd->add_option("A B", args->inputs, "the two meshes (or one MODEL with --block-a/--block-b)")
        ->required()
        ->expected(1, 2);
    cmd->add_option("-o,--output", args->out, "merged conforming mesh (.vtu .vtk .msh .exo .e)")
        ->required();
    cmd->add_option("--modify", args->modify, "which sides may change")
        ->check(CLI::IsMember({"a", "b", "both"}))
        ->default_val("both");
    cmd->add_option("--depth", args->depth, "layers of hexes the changes reach, at first")
        ->default_val(2)
        ->check(CLI::Range(1, 1000));
    cmd->add_option("--max-depth", args->max_depth,
                    "how deep the changes may reach when the interface cannot be matched at "
                    "--depth (the depth is doubled up to this); 0: no limit, until the side that "
                    "changes is changed through (all its layers); at most --depth: never deeper")
        ->default_val(0)
        ->check(CLI::Range(0, 1000));
    cmd->add_option("--acceptable-quality", args->acceptable_quality,
                    "a result whose minimum scaled Jacobian is below this is smoothed again; "
                    "if it is still below (and below the input's own), the next attempt is "
                    "made too, and the best result kept")
        ->default_val(0.3)
        ->check(CLI::Range(0.0, 1.0));
    cmd->add_flag("--no-retry", args->no_retry,
                  "one attempt, as asked: with --modify both, no attempt with one side only, "
                  "and none deeper than --depth");
    cmd->add_option("--delta", args->delta, "chord equality tolerance (Definition 1); 0: 0.2 h")
        ->default_val(0)
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--gamma", args->gamma, "relaxed pairing and dicing tolerance; 0: 0.75 h")
        ->default_val(0)
        ->check(CLI::NonNegativeNumber);
    cmd->add_option(
           "--beta", args->beta,
           "surface coincidence tolerance (4.1); 0: 0.1 h, or the sags of a curved interface")
        ->default_val(0)
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--surface-a", args->surface_a, "A's interface surface, id or name");
    cmd->add_option("--surface-b", args->surface_b, "B's interface surface, id or name");
    cmd->add_option("--block-a", args->block_a, "with one MODEL: the block id of A");
    cmd->add_option("--block-b", args->block_b, "with one MODEL: the block id of B");
    cmd->add_option("--report", args->report, "write the report as JSON to this file");
    cmd->add_option("--max-operations", args->max_operations,
                    "give an attempt up after this many sheet operations; 0: 4 per chord of "
                    "both sides + 16, and sooner when operations stop bringing the unpaired "
                    "chords down (2 x their number at the start, at least 32, without a new "
                    "fewest) or would dice a sheet thinner than 0.001 h; a number given turns "
                    "those rules off")
        ->default_val(0)
        ->check(CLI::NonNegativeNumber);
    cmd->add_flag("--no-smooth", args->no_smooth,
                  "do not smooth after the operations (by default the changed layers are "
                  "smoothed, never lowering the worst hex, then again around the worst hexes "
                  "while that raises them)");
    add_input_options(cmd, args->input);
    cmd->add_flag("-q,--quiet", args->quiet, "print nothing on success");
    add_output_options(cmd, args->output);
    cmd->footer("\n" + about +
                "\n\nExamples:\n"
                "  hexmatch match plate.msh stiffener.msh -o joined.vtu --modify a\n"
                "  hexmatch match assembly.exo --block-a 1 --block-b 2 -o joined.exo "
                "--report report.json\n"
                "Exit codes: 0 matched and written; 2 bad arguments or input (4.1 not met); "
                "3 the interface cannot be matched (the unpaired chords are listed, nothing "
                "is written).");
    return [args] { return run(*args); };
}

} // namespace hexmatch
