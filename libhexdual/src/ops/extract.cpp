#include "hexdual/ops/extract.hpp"

#include "hexdual/smooth.hpp"
#include "merge.hpp"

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
    auto p = plan(mesh, a, b);
    if (auto* r = std::get_if<Refusal>(&p))
        return *r;
    return std::nullopt;
}

EditResult extract_sheet(EditableMesh& mesh, Index a, Index b, const OpOptions& options) {
    auto p = plan(mesh, a, b);
    if (auto* r = std::get_if<Refusal>(&p)) {
        EditResult out;
        out.refusal = std::move(*r);
        return out;
    }
    mesh.begin_edit();
    EditResult r = detail::apply_merge(mesh, std::move(std::get<detail::MergePlan>(p)));
    finish_operation(mesh, r, options,
                     "extracting the sheet through edge " + std::to_string(a) + "-" +
                         std::to_string(b));
    return r;
}

} // namespace hexdual::ops
