// hexmatch smooth IN -o OUT [--iterations N]: constrained smoothing of the whole mesh.
#include "op_common.hpp"

#include "hexdual/smooth.hpp"

#include <memory>
#include <numeric>

namespace hexmatch {

Action add_smooth(CLI::App& app) {
    struct Args : OpArgs {
        int iterations = 4;
    };
    auto args = std::make_shared<Args>();
    auto* cmd = app.add_subcommand(
        "smooth", "Smooth the mesh, keeping boundary nodes on the original boundary");
    cmd->footer("Volume nodes move freely, surface and curve nodes are projected back onto their "
                "original surface or curve, geometric vertices stay. Inverted hexes are untangled "
                "first; no accepted move lowers the minimum scaled Jacobian. Then, where the worst "
                "hexes are few (rows of equal hexes, such as a pillow's corners, where no single "
                "node's move raises its worst hex), their nodes are swept to their neighbours' "
                "centres and smoothed again with those around them, as long as the minimum "
                "rises.\nExample: hexmatch "
                "smooth matched.exo -o smoothed.exo --iterations 8");
    add_op_options(cmd, *args);
    cmd->add_option("--iterations", args->iterations, "rounds of untangle, Laplacian, optimise")
        ->default_val(4)
        ->check(CLI::Range(1, 1000));
    return [args] {
        return run_op("smooth", *args, [&](hexdual::EditableMesh& m, const hexdual::OpOptions&) {
            hexdual::EditResult r;
            if (args->no_smooth)
                return r;
            hexdual::SmoothOptions o;
            o.iterations = args->iterations;
            o.patch_below = 1; // then around the worst hexes, while they are few and rise
            const auto rep = hexdual::smooth_all(m, o);
            r.quality = {true, rep.min_before, rep.min_after, rep.inverted_after};
            return r;
        });
    };
}

} // namespace hexmatch
