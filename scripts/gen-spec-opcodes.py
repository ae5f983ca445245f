#!/usr/bin/env python3
"""Generate the opcode table of formats/SPEC.md from formats/include/formats/isa.def.

    scripts/gen-spec-opcodes.py                      print the table (markdown)
    scripts/gen-spec-opcodes.py --check formats/SPEC.md
                                                     exit 1 if the table in the file is stale
    scripts/gen-spec-opcodes.py --write formats/SPEC.md
                                                     rewrite the table in the file

The table lives between the marker lines

    <!-- BEGIN OPCODES (scripts/gen-spec-opcodes.py) -->
    <!-- END OPCODES -->

Only the Python standard library is used.
"""

import argparse
import difflib
import os
import re
import sys

BEGIN = "<!-- BEGIN OPCODES (scripts/gen-spec-opcodes.py) -->"
END = "<!-- END OPCODES -->"

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_ISA = os.path.join(ROOT, "formats", "include", "formats", "isa.def")

# SMASH_OPCODE(Enum, code, "MNEMONIC", "operands", flags, feature, class, "reads", fold)
ROW = re.compile(
    r'^\s*SMASH_OPCODE\(\s*(\w+)\s*,\s*(0[xX][0-9A-Fa-f]+|\d+)\s*,\s*"([A-Z0-9]+)"\s*,'
    r'\s*"([DSTPQ]*)"\s*,\s*([^,]+?)\s*,\s*(\w+)\s*,\s*(\w+)\s*,\s*"([a-z ]*)"\s*,\s*(Fold|Keep)\s*\)\s*$'
)

KNOWN_CLASSES = {
    "PerComponent", "Scalar", "Dot", "Vec3", "Quad", "Texture", "Noise", "Effect", "Control", "Matrix",
}

KNOWN_FLAGS = {
    "kLevel", "kHost", "kScalar", "kFragmentOnly", "kTexture", "kProjective", "kNoiseDim",
    "kIfOpen", "kIfElse", "kIfClose", "kLoopOpen", "kLoopBreak", "kLoopClose", "kQuadRead",
}

# Feature enum (isa.h) -> the name stored in the .smb header (isa.cpp).
FEATURE_NAMES = {
    "None": "-",
    "Derivatives": "derivatives",
    "Noise": "noise",
    "Kill": "kill",
    "Branching": "branching",
    "Texture3D": "texture-3d",
    "TextureCube": "texture-cube",
}


class IsaError(Exception):
    pass


def parse_isa(path):
    """Returns the rows of isa.def in table order as dicts."""
    rows = []
    codes = {}
    mnemonics = set()
    with open(path, encoding="utf-8") as f:
        for line_no, line in enumerate(f, 1):
            if not line.lstrip().startswith("SMASH_OPCODE("):
                continue
            m = ROW.match(line)
            if not m:
                raise IsaError("%s:%d: cannot parse SMASH_OPCODE line: %s" % (path, line_no, line.strip()))
            enum, code, mnemonic, operands, flags, feature, cls, reads, fold = m.groups()
            code = int(code, 0)
            flag_set = set(x.strip() for x in flags.split("|"))
            unknown = flag_set - KNOWN_FLAGS
            if unknown:
                raise IsaError("%s:%d: unknown flag(s) %s" % (path, line_no, ", ".join(sorted(unknown))))
            if feature not in FEATURE_NAMES:
                raise IsaError("%s:%d: unknown feature %s" % (path, line_no, feature))
            if cls not in KNOWN_CLASSES:
                raise IsaError("%s:%d: unknown class %s" % (path, line_no, cls))
            read_words = reads.split()
            if len(read_words) != sum(1 for o in operands if o in "SQ"):
                raise IsaError("%s:%d: %d reads words for %d S/Q source operands" %
                               (path, line_no, len(read_words), sum(1 for o in operands if o in "SQ")))
            if not 0 < code < 256:
                raise IsaError("%s:%d: code 0x%X is not 1..255" % (path, line_no, code))
            if code in codes:
                raise IsaError("%s:%d: code 0x%02X is already used by %s" % (path, line_no, code, codes[code]))
            if mnemonic in mnemonics:
                raise IsaError("%s:%d: mnemonic %s appears twice" % (path, line_no, mnemonic))
            codes[code] = mnemonic
            mnemonics.add(mnemonic)
            rows.append({
                "enum": enum, "code": code, "mnemonic": mnemonic, "operands": operands,
                "flags": flag_set, "feature": feature, "class": cls, "reads": read_words,
                "fold": fold == "Fold",
            })
    if not rows:
        raise IsaError("%s: no SMASH_OPCODE lines found" % path)
    return rows


def allowed(flags):
    level = "kLevel" in flags
    host = "kHost" in flags
    if level and "kFragmentOnly" in flags:
        where = "level 1 (fragment) only"
    elif level:
        where = "levels 0, 1"
    else:
        where = ""
    if host:
        where = where + ", host" if where else "host only"
    return where or "nowhere"


def notes(row):
    f = row["flags"]
    out = []
    if "kScalar" in f:
        out.append("scalar")
    if "kTexture" in f:
        out.append("control = target")
    if "kProjective" in f:
        out.append("projective, no CUBE")
    if "kNoiseDim" in f:
        out.append("control = dimension 1-3")
    if "kQuadRead" in f:
        out.append("reads the 2x2 quad at level 1")
    for flag, text in (("kIfOpen", "opens IF"), ("kIfElse", "IF's else branch"), ("kIfClose", "closes IF"),
                       ("kLoopOpen", "opens LOOP"), ("kLoopBreak", "leaves innermost LOOP"),
                       ("kLoopClose", "closes LOOP")):
        if flag in f:
            out.append(text)
    return "; ".join(out) if out else "-"


def feature(row):
    name = FEATURE_NAMES[row["feature"]]
    if "kTexture" in row["flags"]:
        extra = "texture-3d if 3D, texture-cube if CUBE"
        return extra if name == "-" else name + "; " + extra
    return name


def table(rows):
    lines = [
        "| Code | Mnemonic | Operands | Words | Allowed in | Notes | Feature | Class | Reads | Folded |",
        "|------|----------|----------|-------|------------|-------|---------|-------|-------|--------|",
    ]
    for r in rows:
        ops = "`%s`" % r["operands"] if r["operands"] else "(none)"
        reads = " ".join(r["reads"]) if r["reads"] else "-"
        lines.append("| 0x%02X | %s | %s | %d | %s | %s | %s | %s | %s | %s |" % (
            r["code"], r["mnemonic"], ops, 1 + len(r["operands"]), allowed(r["flags"]), notes(r), feature(r),
            r["class"], reads, "yes" if r["fold"] else "no"))
    return lines


def split_block(text, path):
    """Returns (before, block lines, after) around the marker lines."""
    lines = text.split("\n")
    try:
        b = lines.index(BEGIN)
        e = lines.index(END, b + 1)
    except ValueError:
        raise IsaError("%s: the marker lines\n  %s\n  %s\nare missing or out of order" % (path, BEGIN, END))
    return lines[:b + 1], lines[b + 1:e], lines[e:]


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    group = ap.add_mutually_exclusive_group()
    group.add_argument("--check", metavar="SPEC", help="exit 1 if the opcode table in SPEC is not up to date")
    group.add_argument("--write", metavar="SPEC", help="rewrite the opcode table in SPEC")
    ap.add_argument("--isa", default=DEFAULT_ISA, help="path to isa.def (default: %(default)s)")
    args = ap.parse_args(argv)
    try:
        generated = table(parse_isa(args.isa))
        if not args.check and not args.write:
            sys.stdout.write("\n".join(generated) + "\n")
            return 0
        path = args.check or args.write
        with open(path, encoding="utf-8") as f:
            text = f.read()
        before, block, after = split_block(text, path)
        if args.check:
            if block == generated:
                return 0
            sys.stderr.write("%s: the opcode table differs from %s\n" % (path, args.isa))
            diff = difflib.unified_diff(block, generated, fromfile=path + " (opcode table)",
                                        tofile="generated from isa.def", lineterm="")
            for line in diff:
                sys.stderr.write(line + "\n")
            sys.stderr.write("hint: run  scripts/gen-spec-opcodes.py --write %s\n" % path)
            return 1
        new_text = "\n".join(before + generated + after)
        if new_text != text:
            with open(path, "w", encoding="utf-8") as f:
                f.write(new_text)
        return 0
    except (IsaError, OSError) as e:
        sys.stderr.write("gen-spec-opcodes: %s\n" % e)
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
