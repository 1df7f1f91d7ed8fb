# The attempts of a `hexmatch match --report` JSON, as the bench scripts print them: per
# attempt its sides, dN the depth, gX a gamma given or relaxed, nfd without repeating fruitless
# dices, then the minimum scaled Jacobian it matched at or the chords it left unpaired.
def attempts(report):
    return "; ".join("%s d%d%s%s %s" % (t["modify"], t["depth"],
                                        " g%.2f" % t["gamma"] if t["gamma"] > 0 else "",
                                        "" if t.get("repeat_fruitless_dice", True) else " nfd",
                                        ("%.2f" % t["min_scaled_jacobian"]) if t["matched"]
                                        else "%d left" % t["unpaired"])
                     for t in report.get("attempts", []))


def outcome(report):
    if report["conforming"]:
        return "matched, min SJ %.3f" % report["after"]["min_scaled_jacobian"]
    return "not matched: %d chord(s)" % len(report["unmatched"])
