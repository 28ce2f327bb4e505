#!/usr/bin/env bash
# Repoints references to the design and physics specifications that lived outside the
# repository (DESIGN.md, PHYSICS.md) at the project's own docs/design.md and
# docs/physics.md, with the section numbers of those documents (issue 27).
#
#   scripts/dev/repoint-design-refs.sh [--dry-run] [--check] [--no-format] [PATH...]
#
# PATH...      files or directories to process (default: every file git tracks)
# --dry-run    report what would change, write nothing
# --check      write nothing; exit 1 if any reference to DESIGN.md or PHYSICS.md is left
# --no-format  do not run clang-format on the C and C++ files it changed
#
# Idempotent: it rewrites only the text "DESIGN.md" / "PHYSICS.md" (upper case, not part
# of a longer path) and the section reference that follows it, so a second run finds
# nothing to do. Run it again after merging a branch that still cites the old names; it
# touches nothing else. Changed C/C++ files are then passed through clang-format (the
# longer names can push a comment past the column limit), when clang-format is on PATH.
#
# Section map (old -> new):
#   DESIGN.md  §1 conventions -> docs/design.md §1   §2 modules -> §2
#              §3 files       -> §3, or its subsection when the line says which file:
#                                config §3.1, packing import §3.2, run.json / run
#                                directory §3.3, frame files §3.4, report §3.6
#              §4 command lines -> §4            "determinism" -> §5
#   PHYSICS.md §1 geometry, density -> docs/physics.md §1   §2 contacts -> §2
#              §3 nonlocal -> §3 ("which pairs" §3.4, the clamp §3.2, the fixed point
#                             §3.5; the staggered scheme and dgNL/dx §4.1)
#              §4 statistics -> §6, or its subsection when the line says which: Gap,
#                             bulk, coordination, binomial §6.1, pressures §6.2, laws
#                             §6.3, PP/PW networks and distributions §6.4
#              §5 deposition -> §5   §6 verification cases V1-V10 -> §7   §7 paper -> §8
set -euo pipefail
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)"

mode=write format=1 paths=()
while (($#)); do
  case $1 in
    --dry-run) mode=dry ;;
    --check) mode=check ;;
    --no-format) format=0 ;;
    -h | --help) sed -n '2,30p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "repoint-design-refs: unknown option $1" >&2; exit 2 ;;
    *) paths+=("$1") ;;
  esac
  shift
done

files=$(mktemp) changed_list=$(mktemp)
trap 'rm -f -- "$files" "$changed_list"' EXIT
git ls-files -z -- "${paths[@]}" >"$files"
python3 - "$mode" "$files" "$changed_list" <<'PYTHON'
import re
import sys

mode, files, changed_list = sys.argv[1], sys.argv[2], sys.argv[3]
# The two documents themselves and this script name the old files on purpose.
EXCLUDED = {"docs/design.md", "docs/physics.md", "scripts/dev/repoint-design-refs.sh"}

D = r"(?<![\w/.-])DESIGN\.md"
P = r"(?<![\w/.-])PHYSICS\.md"
# Between two words of a reference: blanks, or a line break with a comment leader.
SEP = r"(?:[ \t]+|[ \t]*\n[ \t]*(?:/{2,3}|#|\*)?[ \t]*)"
DESIGN, PHYSICS = "docs/design.md", "docs/physics.md"

PHYSICS_SECTIONS = {"1": "1", "2": "2", "3": "3", "4": "6", "5": "5", "6": "7", "7": "8"}
DESIGN_SECTIONS = {"1": "1", "2": "2", "3": "3", "4": "4"}


def line_before(text, start):
    """The text of the match's own line before it."""
    return text[text.rfind("\n", 0, start) + 1:start]


def design_section(old, text, start, end):
    """New design.md section for old section `old` at text[start:end]."""
    new = DESIGN_SECTIONS.get(old, old)
    if old != "3":
        return new
    before, after = line_before(text, start), text[end:end + 60]
    if "Frame files" in before:
        return "3.4"
    if "report" in before or after.lstrip().startswith("fixes the keys"):
        return "3.6"
    if "run.json" in before or "run directory" in before:
        return "3.3"
    if "config" in before or "The example of" in before:
        return "3.1"
    if "packing" in before.lower() or after.startswith(', "Packing import"'):
        return "3.2"
    return "3"


def physics_section(old, text, start):
    """New physics.md section for old section `old` at text[start:]."""
    new = PHYSICS_SECTIONS.get(old, old)
    before = line_before(text, start).lower()
    if old == "3" and "fixed point" in before:
        return "3.5"
    if old != "4":
        return new
    for words, section in [(("distribution", "network"), "6.4"), (("pressure",), "6.2"),
                           (("law",), "6.3"), (("coordination", "binomial", "bulk"), "6.1")]:
        if any(word in before for word in words):
            return section
    return new


def joined(name, sep1, sep2, section):
    """name + § section, keeping a line break that stood between the old words."""
    sep = sep2 if "\n" in sep2 else sep1
    return f"{name}{sep if chr(10) in sep else ' '}§{section}"


RULES = []  # (pattern, replacement function of the match and the text)


def rule(pattern, make):
    RULES.append((re.compile(pattern), make))


def fixed(replacement):
    return lambda m, text: replacement


# paper.tex lay beside the specifications, outside the repository too.
rule(r"(paper\.tex`?) beside " + D, lambda m, t: m.group(1) + ", not in this repository")

# PHYSICS.md: phrases that name a subsection.
for context, section in [
    (r', Reading "Gap"', "6.1"), (r", Reading\)", "6.4"), (r"'s Gap", "6.1"),
    (r" reading: alpha_PP", "6.3"), (r": the particle-particle reduction", "6.4"),
    (r', "which pairs"', "3.4"), (SEP + r"(?:says|warns)" + SEP + r"(?:the|that)", "4.1"),
]:
    rule(P + "(" + SEP + r")section(" + SEP + r")(\d)(?=" + context + ")",
         lambda m, t, s=section: joined(PHYSICS, m.group(1), m.group(2), s))
# In these contexts a blank may be a line break with a comment leader: {S}.
for context, section in [
    (r"(?:'s|,)?{S}\(?\"which pairs\"", "3.4"), (r"{S}asks{S}for{S}\(\"which pairs\"", "3.4"),
    (r":{S}clamp{S}and{S}count", "3.2"), (r":{S}the{S}wall{S}is{S}a{S}support", "5"),
    (r"{S}is{S}K{S}={S}dF/dx", "4.1"), (r"'s{S}definition", "3.1"), (r",{S}the{S}nonlocal", "2-§3"),
    (r"{S}warns{S}of", "3.5"), (r"{S}quotes{S}1\.0424", "6.4"), (r"'s{S}4{S}decimals", "6.4"),
    (r"'s{S}analytic{S}cases", "7"),
]:
    rule(P + "(?=" + context.replace("{S}", SEP) + ")", fixed(f"{PHYSICS} §{section}"))
# PHYSICS.md V5, V1-V3, V4/V6: the verification cases.
rule(P + "(" + SEP + r")(?=V\d)", lambda m, t: f"{PHYSICS} §7{m.group(1)}")
# PHYSICS.md sections 2-3 / 2 and 3.
rule(P + "(" + SEP + r")sections(" + SEP + r")(\d)(-| and )(\d)",
     lambda m, t: joined(PHYSICS, m.group(1), m.group(2), PHYSICS_SECTIONS.get(m.group(3), m.group(3)))
     + m.group(4) + "§" + PHYSICS_SECTIONS.get(m.group(5), m.group(5)))
# PHYSICS.md section N / PHYSICS.md §N.
rule(P + "(" + SEP + r")section(" + SEP + r")(\d)(?!\d|\.\d)",
     lambda m, t: joined(PHYSICS, m.group(1), m.group(2), physics_section(m.group(3), t, m.start())))
rule(P + r" ?§ ?(\d)(?!\d|\.\d)", lambda m, t: f"{PHYSICS} §{PHYSICS_SECTIONS.get(m.group(1), m.group(1))}")

# DESIGN.md.
rule(D + r"(?=: determinism)", fixed(f"{DESIGN} §5"))
rule(D + r"(?='s example)", fixed(f"{DESIGN} §3.1"))
rule(r"(?<=the form of )" + D + r"(?=\))", fixed(f"{DESIGN} §3.1"))
rule(D + "(" + SEP + r")sections(" + SEP + r")(\d)(-| and )(\d)",
     lambda m, t: joined(DESIGN, m.group(1), m.group(2), DESIGN_SECTIONS.get(m.group(3), m.group(3)))
     + m.group(4) + "§" + DESIGN_SECTIONS.get(m.group(5), m.group(5)))
rule(D + "(" + SEP + r")section(" + SEP + r")(\d)(?!\d|\.\d)",
     lambda m, t: joined(DESIGN, m.group(1), m.group(2),
                         design_section(m.group(3), t, m.start(), m.end())))
rule(D + r" ?§ ?(\d)(?!\d|\.\d)",
     lambda m, t: f"{DESIGN} §{design_section(m.group(1), t, m.start(), m.end())}")

# Anything else: the document without a section.
rule(D, fixed(DESIGN))
rule(P, fixed(PHYSICS))

LEFT = re.compile(D + "|" + P)

total, left, changed = 0, 0, []
for name in open(files, "rb").read().split(b"\0"):
    path = name.decode()
    if not path or path in EXCLUDED:
        continue
    try:
        raw = open(path, "rb").read()
    except (IsADirectoryError, FileNotFoundError):
        continue  # a submodule, or deleted in the work tree
    if b"\0" in raw or (b"DESIGN.md" not in raw and b"PHYSICS.md" not in raw):
        continue
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        continue
    if mode == "check":
        found = len(LEFT.findall(text))
        if found:
            print(f"{path}: {found} reference(s) to DESIGN.md / PHYSICS.md")
            left += found
        continue
    count = 0
    for pattern, make in RULES:
        text, found = pattern.subn(lambda match: make(match, match.string), text)
        count += found
    if count:
        total += count
        changed.append(path)
        print(f"{path}: {count}")
        if mode == "write":
            with open(path, "w", encoding="utf-8", newline="") as out:
                out.write(text)

if mode == "check":
    print(f"repoint-design-refs: {left} reference(s) left")
    sys.exit(1 if left else 0)
verb = "would repoint" if mode == "dry" else "repointed"
print(f"repoint-design-refs: {verb} {total} reference(s) in {len(changed)} file(s)")
with open(changed_list, "w") as out:
    out.write("".join(p + "\n" for p in changed))
PYTHON

if [[ $mode == write && $format == 1 ]] && command -v clang-format >/dev/null; then
  grep -E '\.(c|cc|cpp|h|hpp)$' "$changed_list" | while read -r file; do
    clang-format -i -- "$file"
  done
fi
