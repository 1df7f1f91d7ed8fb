#include "hexdual/ops/extract.hpp"

#include "merge.hpp"
#include "planned.hpp"

namespace hexdual::ops {

namespace {

std::variant<detail::MergePlan, Refusal> plan(const EditableMesh& mesh, Index a, Index b) {
    if (auto r = detail::not_an_edge(mesh, a, b))
        return *r;
    const LocalSheet sheet = mesh.sheet(a, b);
    return detail::plan_merge(mesh, sheet.edges, sheet.hexes,
                              "extracting the sheet through edge " + std::to_string(a) + "-" +
                                  std::to_string(b));
}

} // namespace

std::optional<Refusal> check_extract(const EditableMesh& mesh, Index a, Index b) {
    return detail::refusal_of(plan(mesh, a, b));
}

EditResult extract_sheet(EditableMesh& mesh, Index a, Index b, const OpOptions& options) {
    return detail::carry_out(
        mesh, plan(mesh, a, b),
        [](EditableMesh& m, detail::MergePlan p) { return detail::apply_merge(m, std::move(p)); },
        options,
        "extracting the sheet through edge " + std::to_string(a) + "-" + std::to_string(b));
}

} // namespace hexdual::ops
