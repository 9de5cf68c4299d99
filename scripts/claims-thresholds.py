#!/usr/bin/env python3
"""Prints the table of docs/claims.md, "Every threshold and the words it comes from": one row
per claim of pipelines/claims.toml with the paper's words, the statistic's threshold or margin
and the claim's `why` (the reading of the words that fixes it). Regenerate after any change to
the claims file:

    python3 scripts/claims-thresholds.py > /tmp/t.md   # then paste it over the section's table

`crates/claims/src/tests.rs` checks that the section lists exactly the file's claims.
"""
import sys
import tomllib

path = sys.argv[1] if len(sys.argv) > 1 else "pipelines/claims.toml"
with open(path, "rb") as f:
    spec = tomllib.load(f)


def cell(s):
    return str(s).replace("|", "\\|").replace("\n", " ")


def threshold(c):
    k = c["kind"]
    if k == "probability":
        side = f"> {c['above']}" if "above" in c else f"< {c['below']}"
        comb = c.get("combine", "pooled")
        return f"P {side}" + ("" if comb == "pooled" else f" ({comb} point)")
    if k == "ordering":
        return f"a - b > {c.get('margin', 0.0)}"
    if k == "trend":
        return f"{c.get('direction', 'increasing')} (Jonckheere z, no margin)"
    if k == "monotone":
        return f"{c.get('direction', 'increasing')}: no step the other way by more than {c['step_margin']}, total more than {c['effect']}"
    if k == "equivalence":
        if c.get("relative_margin"):
            return f"within {c['margin']:.0%} of the reference level's estimate"
        return f"within {c['margin']} of the reference level"
    if k == "range":
        return f"in [{c['range'][0]}, {c['range'][1]}]"
    return k


print("| claim | family | the words | threshold | why (the reading that fixes it) |")
print("|---|---|---|---|---|")
for c in spec["claim"]:
    print(
        f"| `{c['id']}` | {c.get('family', 'registered')} | \"{cell(c['quote'])}\" ({cell(c['panel'])}) | "
        f"{cell(threshold(c))} | {cell(c['why'])} |"
    )
