#!/usr/bin/env python3
"""A paper config scaled to N spheres, the one rule every study script uses.

    scripts/scaled-config.py SOURCE TARGET SPHERES [SECTION.KEY=VALUE ...]

The die diameter is scaled by (SPHERES / count)^(1/3), which keeps the bed's aspect (as
bench/macro.sh does, so that runs made by one script resume under another); each
SECTION.KEY=VALUE then sets a key, VALUE read as JSON (a bare word as a string), e.g.
solver.force_tolerance=1e-6 or solver.strategy=fire_newton.
"""
import json
import sys


def main(argv):
    if len(argv) < 4:
        sys.exit(__doc__.strip())
    source, target, spheres = argv[1], argv[2], int(argv[3])
    with open(source) as file:
        config = json.load(file)
    config["die"]["diameter"] *= (spheres / config["particles"]["count"]) ** (1 / 3)
    config["particles"]["count"] = spheres
    for setting in argv[4:]:
        path, _, text = setting.partition("=")
        section, _, key = path.partition(".")
        if not key or not text:
            sys.exit(f"scaled-config: expected SECTION.KEY=VALUE, got '{setting}'")
        try:
            value = json.loads(text)
        except json.JSONDecodeError:
            value = text
        config.setdefault(section, {})[key] = value
    with open(target, "w") as out:
        json.dump(config, out, indent=1)
        out.write("\n")


if __name__ == "__main__":
    main(sys.argv)
