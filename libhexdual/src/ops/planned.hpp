// Internal: what every planned operator does with its plan. check_*() reports the plan's
// refusal; the operator applies the plan inside the mesh's journal, smooths, and keeps the edit
// only if nothing around it is left inverted (finish_operation, smooth.hpp).
#pragma once

#include "hexdual/edit.hpp"
#include "hexdual/smooth.hpp"

#include <optional>
#include <string>
#include <variant>

namespace hexdual::ops::detail {

template <class Plan>
std::optional<Refusal> refusal_of(const std::variant<Plan, Refusal>& plan) {
    if (const auto* r = std::get_if<Refusal>(&plan))
        return *r;
    return std::nullopt;
}

template <class Plan, class Apply>
EditResult carry_out(EditableMesh& mesh, std::variant<Plan, Refusal> plan, Apply apply,
                     const OpOptions& options, const std::string& what) {
    if (auto* r = std::get_if<Refusal>(&plan)) {
        EditResult out;
        out.refusal = std::move(*r);
        return out;
    }
    mesh.begin_edit();
    EditResult r = apply(mesh, std::move(std::get<Plan>(plan)));
    finish_operation(mesh, r, options, what);
    return r;
}

} // namespace hexdual::ops::detail
