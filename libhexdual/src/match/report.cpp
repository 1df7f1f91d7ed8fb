// The report of a matching run as JSON and as text (match_report.hpp).
#include "hexdual/match_report.hpp"

#include <nlohmann/json.hpp>

#include <iomanip>
#include <optional>
#include <sstream>

namespace hexdual {

namespace {

std::string point(Vec3 p) {
    std::ostringstream s;
    s << std::setprecision(5) << "(" << p.x << ", " << p.y << ", " << p.z << ")";
    return s.str();
}

nlohmann::json counts_json(const MatchReport::Counts& c) {
    return {{"elements", c.elements},           {"elements_a", c.elements_a},
            {"elements_b", c.elements_b},       {"min_scaled_jacobian", c.min_scaled_jacobian},
            {"min_scaled_jacobian_a", c.min_a}, {"min_scaled_jacobian_b", c.min_b}};
}

// "1: both sides, depth 2, 61 chords unpaired; 2: A only, depth 2, 6 chords unpaired; ..."
std::string attempts_text(const std::vector<MatchAttempt>& attempts) {
    std::ostringstream os;
    for (std::size_t k = 0; k < attempts.size(); ++k) {
        const MatchAttempt& a = attempts[k];
        os << (k ? "; " : "") << k + 1 << ": " << sides_name(a.modify) << ", depth " << a.depth;
        if (a.gamma > 0)
            os << ", gamma " << std::setprecision(3) << a.gamma;
        if (!a.repeat_fruitless_dice)
            os << ", no fruitless dice repeated";
        os << ", ";
        if (a.matched)
            os << "matched, min scaled Jacobian " << std::fixed << std::setprecision(3)
               << a.min_scaled_jacobian << std::defaultfloat;
        else
            os << a.unpaired << " chord(s) unpaired";
        os << (a.whole ? " (changed through)" : "");
    }
    return os.str();
}

} // namespace

std::string report_json(const MatchReport& r, const std::vector<MatchOperation>& ops,
                        const StepSeconds& seconds, double total, int indent) {
    nlohmann::json j;
    j["conforming"] = r.conforming;
    j["before"] = counts_json(r.before);
    if (r.conforming)
        j["after"] = counts_json(r.after);
    j["interface"] = {{"surface_a", r.surface_a},
                      {"surface_a_name", r.surface_a_name},
                      {"surface_b", r.surface_b},
                      {"surface_b_name", r.surface_b_name},
                      {"chords_a", r.chords_a},
                      {"chords_b", r.chords_b},
                      {"pairs_initial", r.pairs_initial},
                      {"pairs_relaxed", r.pairs_relaxed},
                      {"quads_after", r.quads_after},
                      {"chords_inserted_a", r.inserted_a},
                      {"chords_inserted_b", r.inserted_b},
                      {"chords_extracted_a", r.extracted_a},
                      {"chords_extracted_b", r.extracted_b},
                      {"extractions_of_two_chords", r.paired_extractions},
                      {"nodes_moved_a", r.nodes_moved_a},
                      {"nodes_moved_b", r.nodes_moved_b},
                      {"chords_given_up_for_crossings", r.crossing_give_ups},
                      {"chords_given_up_in_turn", r.crossing_give_ups_in_turn},
                      {"took_every_chord", r.took_every_chord},
                      {"took_every_chord_refusal", r.took_every_chord_refusal}};
    j["tolerances"] = {{"delta", r.delta}, {"gamma", r.gamma}, {"beta", r.beta}};
    j["modify"] = modify_name(r.modify);
    j["depth"] = r.depth;
    j["attempt_reported"] = r.attempt_reported; // index into "attempts"
    auto& tries = j["attempts"] = nlohmann::json::array();
    for (const MatchAttempt& a : r.attempts)
        tries.push_back({{"modify", modify_name(a.modify)},
                         {"depth", a.depth},
                         {"gamma", a.gamma},
                         {"matched", a.matched},
                         {"min_scaled_jacobian", a.min_scaled_jacobian},
                         {"unpaired", a.unpaired},
                         {"operations", a.operations},
                         {"changed_through", a.whole},
                         {"repeat_fruitless_dice", a.repeat_fruitless_dice},
                         {"seconds", a.seconds}});
    j["operations"] = r.operations;
    auto& list = j["operation_list"] = nlohmann::json::array();
    for (const auto& op : ops)
        list.push_back({{"kind", op.kind},
                        {"side", std::string(1, op.side)},
                        {"detail", op.detail},
                        {"hexes_before", op.hexes_before},
                        {"hexes_after", op.hexes_after}});
    auto& un = j["unmatched"] = nlohmann::json::array();
    for (const auto& u : r.unmatched) {
        nlohmann::json pts = nlohmann::json::array();
        for (const Vec3& p : u.polyline)
            pts.push_back({p.x, p.y, p.z});
        nlohmann::json way = nlohmann::json::array();
        for (const ChordInTheWay& w : u.in_the_way) {
            nlohmann::json wp = nlohmann::json::array();
            for (const Vec3& p : w.polyline)
                wp.push_back({p.x, p.y, p.z});
            way.push_back({{"chord", w.chord}, {"crossed", w.crossed}, {"polyline", wp}});
        }
        un.push_back({{"side", std::string(1, u.side)},
                      {"chord", u.chord},
                      {"reason", u.reason},
                      {"polyline", pts},
                      {"in_the_way", way}});
    }
    j["seconds"] = total;
    nlohmann::json steps = nlohmann::json::object();
    for (const auto& [name, s] : seconds)
        steps[name] = s;
    j["seconds_by_step"] = steps;
    return j.dump(indent);
}

std::string report_text(const MatchReport& r) {
    std::ostringstream os;
    os << "  interface     A: surface " << r.surface_a
       << (r.surface_a_name.empty() ? "" : " '" + r.surface_a_name + "'") << "    B: surface "
       << r.surface_b << (r.surface_b_name.empty() ? "" : " '" + r.surface_b_name + "'") << "\n";
    os << "  chords        A " << r.chords_a << ", B " << r.chords_b << "; pairs "
       << r.pairs_initial << " within delta " << std::setprecision(3) << r.delta << ", "
       << r.pairs_relaxed << " after alignment (gamma " << r.gamma << ")\n";
    os << "  chords added  A " << r.inserted_a << ", B " << r.inserted_b << "; removed A "
       << r.extracted_a << ", B " << r.extracted_b << "\n";
    os << "  operations   ";
    for (const auto& [k, n] : r.operations)
        os << " " << k << " " << n;
    os << "\n";
    os << "  interface quads " << r.quads_after << " (nodes moved: A " << r.nodes_moved_a << ", B "
       << r.nodes_moved_b << ")\n";
    if (r.attempts.size() > 1)
        os << "  attempts      " << attempts_text(r.attempts) << "\n";
    if (r.conforming && r.after.min_scaled_jacobian < r.acceptable_quality &&
        r.after.min_scaled_jacobian < r.before.min_scaled_jacobian)
        os << "  note          the minimum scaled Jacobian is below " << r.acceptable_quality
           << " (--acceptable-quality) and no attempt did better: look at the worst hexes "
              "before using the mesh (hexmatch info)\n";
    os << "\n";
    os << "                     elements    min scaled Jacobian\n";
    auto row = [&](const char* name, const MatchReport::Counts& c) {
        os << "  " << std::left << std::setw(18) << name << std::right << std::setw(9) << c.elements
           << "    " << std::fixed << std::setprecision(4) << c.min_scaled_jacobian << "   (A "
           << c.elements_a << " / " << c.min_a << ", B " << c.elements_b << " / " << c.min_b
           << ")\n"
           << std::defaultfloat;
    };
    row("before matching", r.before);
    row("after matching", r.after);
    return os.str();
}

std::string failure_text(const MatchError& e, const std::string& sides,
                         const std::string& nothing_written) {
    const MatchReport& r = e.report();
    const std::string what = e.what();
    std::ostringstream os;
    os << what << (what.ends_with('.') ? "" : ".") << sides << "\n";
    int shown = 0;
    for (const auto& u : r.unmatched) {
        if (++shown > 20) {
            os << "  ... and " << r.unmatched.size() - 20 << " more (see the report)\n";
            break;
        }
        os << "  chord " << u.chord << " of " << u.side << ", from " << point(u.polyline.front())
           << " to " << point(u.polyline.back()) << ": " << u.reason << "\n";
    }
    if (r.attempts.size() > 1) {
        os << "  Attempts: " << attempts_text(r.attempts) << ".";
        if (r.attempt_reported + 1 < r.attempts.size())
            os << " The chords above are attempt " << r.attempt_reported + 1
               << "'s, which left the fewest unpaired.";
        os << "\n";
    }
    if (!r.took_every_chord_refusal.empty())
        os << "  Taking the other face whole (" << (r.modify == Modify::a ? "A" : "B")
           << " changed through) was tried and taken back: " << r.took_every_chord_refusal << "\n";
    os << nothing_written;
    if (!r.unmatched.empty()) {
        // What was not tried already.
        bool tried_both = r.modify == Modify::both;
        for (const MatchAttempt& a : r.attempts)
            tried_both = tried_both || a.modify == Modify::both;
        const bool through = !r.attempts.empty() && r.attempts.back().whole;
        std::vector<std::string> tries;
        if (!tried_both)
            tries.emplace_back("--modify both");
        // With both sides free, the retries change one side alone: between two paved faces, or
        // two mapped ones, the other is worth a try (either may take the other's chords); a
        // mapped face takes a paved one's only changed through, so it is advised when the
        // retries went through.
        const bool alike = (r.irregular_a > 0) == (r.irregular_b > 0);
        std::optional<Modify> alone;
        bool both_alone = false;
        for (const MatchAttempt& a : r.attempts)
            if (a.modify != Modify::both) {
                both_alone = both_alone || (alone && *alone != a.modify);
                alone = a.modify;
            }
        if (tried_both && (alike || through) && alone && !both_alone)
            tries.push_back(std::string("--modify ") + (*alone == Modify::a ? "b" : "a") +
                            " (the retries changed only " + (*alone == Modify::a ? "A" : "B") +
                            ")");
        if (!through)
            tries.emplace_back(r.attempts.size() > 1 ? "a larger --max-depth" : "a larger --depth");
        double gamma = 0; // the loosest pairing tried, if one was relaxed
        for (const MatchAttempt& a : r.attempts)
            gamma = std::max(gamma, a.gamma);
        std::ostringstream g;
        if (gamma > 0)
            g << "a --gamma larger than " << std::setprecision(3) << gamma;
        else
            g << "a larger --gamma";
        g << " for chords that are almost paired";
        tries.push_back(g.str());
        os << " Try ";
        for (std::size_t k = 0; k < tries.size(); ++k)
            os << (k == 0 ? "" : k + 1 == tries.size() ? ", or " : ", ") << tries[k];
        os << ".";
    }
    os << "\n";
    return os.str();
}

} // namespace hexdual
