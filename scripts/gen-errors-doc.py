#!/usr/bin/env python3
"""Generates docs/errors.md: every user-facing error of the formats layer,
of shc, and of the shading language's definitions, each with the trigger that
produces it and the exact message.

  gen-errors-doc.py --shc build/shc/shc \
      --sh-errors build/tests/sh/frontend/sh_error_catalogue --write docs/errors.md
  gen-errors-doc.py --shc build/shc/shc \
      --sh-errors build/tests/sh/frontend/sh_error_catalogue --check docs/errors.md

Every trigger is run for real (shc on a crafted input; the definition errors
by the trigger program tests/sh/frontend/error_catalogue.cpp, which prints
`ID<TAB>message` per trigger), so --check fails when a documented message is
no longer what its trigger produces. Messages of the machine API
(smash::ApiError, the C ABI) are checked by their own tests.
"""
import argparse
import difflib
import html
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

WHAT_TO_DO = {
    "asm": "Fix the text at the line and column named.",
    "rule": "The artifact is malformed or corrupt: rebuild it with shc, or fix the program at the instruction named.",
    "manifest": "Use the manifest written together with the artifact (rebuild both).",
    "file": "Check the path and the permissions of the directory.",
}


# The definition errors of libsh (sh::DefinitionError), by the id the trigger
# program prints: (group, what triggers it, what to do). A trigger the
# program prints that is not here, or an id here it does not print, is an
# error: add a line when adding a trigger.
SH_GROUPS = [
    ("record", "Writing a definition",
     "Raised while the C++ code of a definition runs (an operator, a declaration, a keyword), at the line that did it."),
    ("parse", "Ending a definition",
     "Raised by `SH_END_SHADER`, which parses the recorded definition: the interface it declares and the nesting of "
     "its control keywords."),
    ("module", "Shaders and modules",
     "Raised by `sh::compile` (and `shBindShader`) when the shaders are put together into a module."),
    ("target", "Fitting a target",
     "Raised by the backend (`sh::compile`) when a module does not fit the target it is compiled for "
     "(`libsh/targets/default.json`, or `shc build --target`)."),
]
SH_ERRORS = {
    "io-outside-definition": ("record", "`ShInputColor3f c;` outside any definition",
        "Declare inputs and outputs between `SH_BEGIN_SHADER(level)` and `SH_END_SHADER`."),
    "lookup-outside-definition": ("record", "`t[u]` (a texture lookup) outside any definition",
        "Look textures up inside a definition; on the host, read the image yourself."),
    "discard-outside-definition": ("record", "`discard(x)` outside any definition",
        "Call `discard` inside a fragment shader definition."),
    "keyword-outside-definition": ("record", "`SH_ELSE` (any control keyword) outside any definition",
        "Use `SH_IF`, `SH_WHILE`, ... inside a definition; on the host, use C++'s `if` and loops."),
    "variable-outside-definition": ("record", "a `ShRegColor3f` of a definition kept (by a handle) and read after "
        "`SH_END_SHADER`",
        "Shader variables exist only inside their definition: compute host values from attributes and literals."),
    "variable-of-another-shader": ("record", "a variable of one definition read in the next one",
        "Pass values from the vertex to the fragment shader through an output and the matching input."),
    "swizzle-out-of-range": ("record", "`c(0, 1, 3)` on a 3-component `c`",
        "Components are numbered from 0: use indices below the value's size."),
    "write-mask-repeats": ("record", "`fc(0, 0) = c(1, 2);`",
        "Name each component at most once on the left of an assignment."),
    "assign-to-negation": ("record", "`-x = c;`",
        "Assign to the variable (`x = -c;`)."),
    "attribute-assigned-in-definition": ("record", "`tint = ShColor3f(1.0, 0.0, 0.0);` inside a definition, "
        "where `tint` is a `ShAttributeColor3f`",
        "Attributes are read-only in shaders: set them on the host, outside the definition, or copy the value into "
        "a `ShReg` variable and change that."),
    "attribute-assigned-shader-value": ("record", "an attribute assigned, outside definitions, a variable kept "
        "from a definition",
        "Give attributes host values (literals, other attributes)."),
    "attribute-expression-assigned": ("record", "`(a + b) = c;` inside a definition, where `a` and `b` are "
        "attributes",
        "Assign to a variable."),
    "host-value-assigned-in-definition": ("record", "`host = c;` inside a definition, where `host` is a "
        "`ShColor3f` made outside it (the location in parentheses is where the value was made)",
        "Copy the host value into a `ShReg` variable inside the definition and change the copy, or make it an "
        "attribute and set it on the host."),
    "attribute-pop-without-push": ("record", "`tint.pop()` with no `tint.push()` before",
        "Pair each `pop()` with an earlier `push()`."),
    "matrix-attribute-assigned-in-definition": ("record", "`m = n;` inside a definition, where `m` is a "
        "`ShAttributeProjXform4x4f`",
        "Set matrix attributes on the host, outside the definition."),
    "host-matrix-with-attribute": ("record", "`m * host` inside a definition, where `m` is a matrix attribute and "
        "`host` a `ShProjXform4x4f`",
        "Declare the host matrix as a `ShAttributeMatrix` (the message says so), so the host program can compute "
        "the product."),
    "texture-coordinate-size": ("record", "`t[c(0)]`: a 2D texture looked up with 1 component",
        "Give the texture as many coordinates as its dimensions (one more for a projective lookup)."),
    "discard-in-vertex-shader": ("record", "`discard(p(0))` in a level-0 shader",
        "Discard in the fragment shader (level 1)."),
    "begin-inside-begin": ("record", "`SH_BEGIN_SHADER` twice with no `SH_END_SHADER` between",
        "End each definition with `SH_END_SHADER` before beginning the next; the open one is abandoned."),
    "shader-level-out-of-range": ("record", "`SH_BEGIN_SHADER(2)`",
        "Use level 0 (vertex) or 1 (fragment)."),
    "end-without-begin": ("record", "`SH_END_SHADER` with no definition open",
        "Remove it, or add the missing `SH_BEGIN_SHADER(level)`."),
    "vertex-position-missing": ("parse", "a vertex shader whose last output is a `ShOutputPoint3f`",
        "Declare the device-space position last, as a `ShOutputPoint4f`."),
    "fragment-raster-inputs": ("parse", "a fragment shader with the input `ShInputColor3f c` only",
        "End the fragment shader's inputs with the depth and the 2D position, as the message shows."),
    "fragment-raster-outputs": ("parse", "a fragment shader with the output `ShOutputColor3f fc` only",
        "End the fragment shader's outputs with the depth and the 2D position, as the message shows."),
    "output-read-before-write": ("parse", "`fc *= c;` as the first use of the output `fc`",
        "Assign the output before reading it (or compute in a `ShReg` variable and assign it at the end)."),
    "unmatched-endif": ("parse", "`SH_ENDIF` with no `SH_IF`",
        "Remove the keyword, or add its opening keyword."),
    "unclosed-if": ("parse", "`SH_IF(...) { ... }` with no `SH_ENDIF`",
        "Close the construct before `SH_END_SHADER` (`SH_ENDIF`, `SH_ENDWHILE`, `SH_ENDFOR`)."),
    "mismatched-closer": ("parse", "`SH_IF(...) { ... } SH_ENDWHILE`",
        "Close each construct with its own keyword, innermost first."),
    "break-outside-loop": ("parse", "`SH_BREAK` not inside `SH_WHILE`, `SH_DO` or `SH_FOR`",
        "Use `SH_BREAK` in a loop only."),
    "condition-keyword-misplaced": ("parse", "`SH_ELSEIF(...)` with no `SH_IF` before",
        "`SH_ELSEIF` follows an `SH_IF` block and `SH_UNTIL` an `SH_DO` block: add the opening keyword."),
    "unclosed-do": ("parse", "`SH_DO { ... }` with no `SH_UNTIL(condition)`",
        "End the loop with `SH_UNTIL(condition)`."),
    "empty-shader-compiled": ("module", "`sh::compile(\"m\", {ShShader()})`",
        "Compile shaders made by `SH_BEGIN_SHADER` ... `SH_END_SHADER`."),
    "shader-never-ended": ("module", "a shader begun, abandoned (`shAbandonShader()`) and then compiled",
        "End the definition with `SH_END_SHADER`."),
    "bind-undefined-shader": ("module", "`shBindShader(ShShader())`",
        "Bind a defined shader."),
    "module-level-order": ("module", "`sh::compile(\"m\", {fragment, vertex})`",
        "Give one shader per level, in level order: the vertex shader, then the fragment shader."),
    "module-without-shaders": ("module", "`sh::compile(\"m\", {})`",
        "Give the module at least a vertex shader."),
    "duplicate-attribute-name": ("module", "two attributes named `tint` used by one module",
        "Give each attribute a distinct name: the host sets attributes by name."),
    "duplicate-texture-name": ("module", "two textures named `map` used by one module",
        "Give each texture a distinct name: the host binds textures by name."),
    "target-level-missing": ("target", "`sh::default_target().level(2)`",
        "Ask for a level the target describes (0 or 1 for SMASH)."),
    "target-too-few-levels": ("target", "a vertex and a fragment shader compiled for a target with one level",
        "Compile for a target that describes every level the module has."),
    "too-many-inputs": ("target", "a fragment shader with 3 inputs on a target whose level 1 has `\"inputs\": 2`",
        "Pack values into fewer, larger inputs, or use a target with more."),
    "too-many-outputs": ("target", "a vertex shader with 2 outputs on a target whose level 0 has `\"outputs\": 1`",
        "Pack values into fewer, larger outputs, or use a target with more."),
    "interface-input-count": ("target", "a vertex shader with an output besides the position, and a fragment "
        "shader with the depth and position inputs only",
        "Declare, in the fragment shader, one input per vertex output (but the position), in the same order, then "
        "the depth and position."),
    "interface-component-mismatch": ("target", "a vertex output `ShOutputColor3f` received as a fragment "
        "`ShInputColor4f`",
        "Give each fragment input the size of the vertex output it receives."),
    "fragment-color-missing": ("target", "a fragment shader with the depth and position outputs only",
        "Output a color before the depth and position."),
    "loop-without-branching": ("target", "`SH_WHILE` on a target whose level 1 has `\"branching\": false`",
        "Unroll the loop with a C++ loop around the shader code, or use a target with branching."),
    "discard-unavailable": ("target", "`discard` on a target whose level 1 has `\"kill\": false`",
        "Use a target with `\"kill\": true`, or write a transparent color instead."),
    "texture-units-exceeded": ("target", "two textures on a target whose level 1 has `\"texture_units\": 1`",
        "Use fewer textures (pack them into one), or a target with more texture units."),
    "register-overflow": ("target", "three values live at once on a target whose level 1 has `\"temps\": 1`",
        "Compute values closer to where they are used, as the message says, or use a target with more temps."),
    "too-many-instructions": ("target", "`normalize(c) * c` on a target whose level 1 has "
        "`\"instructions\": 1`",
        "Simplify the shader, or use a target with more instructions."),
    "too-many-constants": ("target", "two attributes on a target whose level 1 has `\"constants\": 1`",
        "Use fewer attributes and literals, or a target with more constant registers."),
}

# shc build: (source under tests/cli/build_inputs/errors, shown -o, extra
# arguments, what to do). Each run compiles a generator (cached by content).
BUILD_RUNS = [
    ("C++ syntax error", "syntax.cpp", "out", [],
     "Fix the C++ error the compiler reported above the line shc adds (its diagnostics, which name your file, "
     "are shown unchanged; only shc's line is listed here)."),
    ("definition error", "definition.cpp", "out", [],
     "Fix the definition at the line named (see the definition errors above); the other modules of the build "
     "are still written."),
    ("unknown -p parameter", "params.cpp", "out", ["-p", "bogus=1"],
     "Use a parameter a module declares: the message lists them (or run the generator with --help)."),
    ("malformed -p value", "params.cpp", "out", ["-p", "scale=abc"],
     "Give a value of the parameter's type, as the message shows."),
    ("output directory cannot be created", "params.cpp", "params.cpp/out", [],
     "Give -o a directory that can be created and written."),
]


def run(shc, args, cwd):
    p = subprocess.run([shc] + args, cwd=cwd, capture_output=True, text=True)
    if p.returncode == 0:
        raise SystemExit("trigger did not fail: shc " + " ".join(args))
    return p.stderr.strip().replace("shc: error: ", "", 1)


def crc_fix(b):
    """Recomputes the header and section checksums of a patched .smb."""
    b = bytearray(b)
    hs = struct.unpack_from("<I", b, 12)[0]
    struct.pack_into("<I", b, 20, 0)
    struct.pack_into("<I", b, 20, zlib.crc32(bytes(b[:hs])))
    at = hs
    while at + 12 <= len(b):
        n = struct.unpack_from("<I", b, at + 4)[0]
        if at + 12 + n > len(b):
            break
        struct.pack_into("<I", b, at + 8, zlib.crc32(bytes(b[at + 12:at + 12 + n])))
        at += 12 + n
    return bytes(b)


def md(s):
    return s.replace("|", "\\|").replace("\n", " ")


def generate(shc, sh_errors):
    out = []
    work = tempfile.mkdtemp(prefix="errors-doc-")
    try:
        golden = open(os.path.join(ROOT, "tests/golden/phong.smb"), "rb").read()

        out.append("# Errors\n")
        out.append("Every user-facing error of the artifact format, of `shc` and of shader definitions, with the input that")
        out.append("triggers it and the exact message. Generated by `scripts/gen-errors-doc.py`;")
        out.append("the `errors_doc` test runs every trigger again and fails if a message changed.")
        out.append("Each message names what went wrong, where (file and byte offset, or line and")
        out.append("column) and the rule id in brackets, which `formats/SPEC.md` describes.\n")

        out.append("## Artifact validation\n")
        out.append("Raised by the `.smb` reader (`shc validate`, the runtime) and by the writer, which")
        out.append("checks its own output (`shc asm`). Trigger: `shc asm tests/error/FILE.sasm`. " + WHAT_TO_DO["rule"] + "\n")
        out.append("| rule | trigger | why | message |")
        out.append("| --- | --- | --- | --- |")
        err_dir = os.path.join(ROOT, "tests/error")
        for name in sorted(os.listdir(err_dir)):
            if not name.endswith(".sasm"):
                continue
            lines = open(os.path.join(err_dir, name)).read().splitlines()
            rule = lines[0].split("expect:")[1].strip()
            why = lines[1].lstrip("; ").strip() if len(lines) > 1 and lines[1].startswith(";") else ""
            msg = run(shc, ["asm", "tests/error/" + name, "-o", os.path.join(work, "out.smb")], ROOT)
            out.append(f"| {rule} | `{name}` | {md(why)} | `{md(msg)}` |")

        out.append("\n## Corrupt and foreign files\n")
        out.append("Trigger: `shc validate FILE` on the golden `phong.smb` changed as described. " + WHAT_TO_DO["rule"] + "\n")
        out.append("| rule | change | message |")
        out.append("| --- | --- | --- |")
        cases = [
            ("a text file", b"this is a text file, not a SMASH artifact\n"),
            ("the first 16 bytes only", golden[:16]),
            ("the first 30 bytes only", golden[:30]),
            ("a letter of the producer name changed", golden[:28] + bytes([golden[28] ^ 1]) + golden[29:]),
            ("byte 200 changed", golden[:200] + bytes([golden[200] ^ 0x55]) + golden[201:]),
            ("major version 2 (checksums repaired)", crc_fix(golden[:4] + b"\x02\x00" + golden[6:])),
            ("4 zero bytes appended", golden + b"\0\0\0\0"),
        ]
        for change, data in cases:
            path = os.path.join(work, "case.smb")
            open(path, "wb").write(data)
            msg = run(shc, ["validate", "case.smb"], work)
            rule = msg[msg.rindex("[") + 1:-1]
            out.append(f"| {rule} | {change} | `{md(msg)}` |")

        out.append("\n## Text form\n")
        out.append("Trigger: `shc asm bad.sasm` with the text shown. " + WHAT_TO_DO["asm"] + "\n")
        out.append("| rule | text | message |")
        out.append("| --- | --- | --- |")
        texts = [
            ".frobnicate\n",
            ".smash 2.0\n",
            ".smash 1.0\n.host temps 0\n  FOO r0, r1\n",
            ".smash 1.0\n.host temps 0\n  ADD r0, r1\n",
            ".smash 1.0\n.host temps 0\n  MOV r0.yx, r1\n",
            ".smash 1.0\n.const c0 0 0 zero 0\n",
            ".smash 1.0\n.const c1 0 0 0 0\n",
            ".smash 1.0\n.host temps 0\n  TEX r0, r1, t0\n",
        ]
        for t in texts:
            open(os.path.join(work, "bad.sasm"), "w").write(t)
            msg = run(shc, ["asm", "bad.sasm", "-o", "bad.smb"], work)
            rule = msg[msg.rindex("[") + 1:-1]
            out.append(f"| {rule} | `{md(t.strip())}` | `{md(msg)}` |")

        out.append("\n## Manifests and files\n")
        out.append("| rule | trigger | message | what to do |")
        out.append("| --- | --- | --- | --- |")
        shutil.copy(os.path.join(ROOT, "tests/golden/phong.smb"), work)
        shutil.copy(os.path.join(ROOT, "tests/golden/julia.json"), work)
        open(os.path.join(work, "broken.json"), "w").write("{ not json")
        shutil.copy(os.path.join(ROOT, "tests/golden/phong.smb"), os.path.join(work, "other.smb"))
        for rule, args, todo in [
            ("manifest-hash-mismatch", ["validate", "phong.smb", "--manifest", "julia.json"], WHAT_TO_DO["manifest"]),
            ("manifest-json", ["validate", "other.smb", "--manifest", "broken.json"], WHAT_TO_DO["manifest"]),
            ("file-write", ["asm", os.path.join(ROOT, "examples/asm/phong.sasm"), "-o", "no/such/dir/x.smb"],
             WHAT_TO_DO["file"]),
        ]:
            msg = run(shc, args, work)
            shown = " ".join("ROOT/" + os.path.relpath(a, ROOT) if a.startswith(ROOT) else a for a in args)
            out.append(f"| {rule} | `shc {shown}` | `{md(msg)}` | {todo} |")

        out.extend(sh_sections(sh_errors))
        out.extend(build_section(shc, work))
    finally:
        shutil.rmtree(work)
    return "\n".join(out) + "\n"


def code_lines(msg):
    """A message as table cell text: one code span per line."""
    return "<br>".join(f"`{md(line)}`" for line in msg.split("\n"))


def sh_sections(sh_errors):
    """The definition errors, from the trigger program's `ID<TAB>message` lines."""
    p = subprocess.run([sh_errors], capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"{sh_errors} failed (exit {p.returncode}):\n{p.stderr}")
    printed = {}
    for line in p.stdout.splitlines():
        ident, _, msg = line.partition("\t")
        printed[ident] = msg.replace("\\n", "\n")
    unknown = sorted(set(printed) - set(SH_ERRORS))
    missing = sorted(set(SH_ERRORS) - set(printed))
    if unknown or missing:
        raise SystemExit("the trigger program and SH_ERRORS in scripts/gen-errors-doc.py differ:"
                         + "".join(f"\n  printed but not described: {i}" for i in unknown)
                         + "".join(f"\n  described but not printed: {i}" for i in missing))
    out = ["\n## Shader definitions (libsh)\n"]
    out.append("A `sh::DefinitionError`: a mistake in a shader written with the language (libsh). Its message")
    out.append("begins with the file and line of the user's code at fault (here `error_catalogue.cpp`, the")
    out.append("trigger program `tests/sh/frontend/error_catalogue.cpp`, whose lines the numbers are; paths")
    out.append("are shown as basenames). `shc build` prints it as `FILE:LINE: error: ...` and writes nothing for")
    out.append("that module. Triggers that pass through `sh::compile` use the default target, changed as")
    out.append("described.")
    for group, title, intro in SH_GROUPS:
        out.append(f"\n### {title}\n")
        out.append(intro + "\n")
        out.append("| id | trigger | message | what to do |")
        out.append("| --- | --- | --- | --- |")
        for ident, msg in printed.items():
            g, trigger, todo = SH_ERRORS[ident]
            if g == group:
                out.append(f"| {ident} | {md(trigger)} | {code_lines(msg)} | {md(todo)} |")
    return out


def build_section(shc, work):
    """shc build on the tiny sources of tests/cli/build_inputs/errors."""
    src = os.path.join(ROOT, "tests/cli/build_inputs/errors")
    out = ["\n## shc build\n"]
    out.append("Trigger: `shc build` run in `tests/cli/build_inputs/errors/` as shown (`out` stands for an")
    out.append("output directory). The whole of stderr is listed, but for a C++ error, where the compiler's own")
    out.append("diagnostics (which depend on the compiler) come first and shc adds the line listed.\n")
    out.append("| error | trigger | message | what to do |")
    out.append("| --- | --- | --- | --- |")
    for n, (what, source, shown_out, extra, todo) in enumerate(BUILD_RUNS):
        out_dir = shown_out if "/" in shown_out else os.path.join(work, f"build{n}")
        args = ["build", source, "-o", out_dir] + extra
        p = subprocess.run([shc] + args, cwd=src, capture_output=True, text=True)
        if p.returncode == 0:
            raise SystemExit("trigger did not fail: shc " + " ".join(args))
        lines = p.stderr.strip().replace(out_dir, shown_out).replace(ROOT + "/", "").splitlines()
        if source == "syntax.cpp":
            lines = [l for l in lines if l.startswith("shc build:")]
        shown = " ".join(["build", source, "-o", shown_out] + extra)
        out.append(f"| {what} | `shc {shown}` | {code_lines(chr(10).join(lines))} | {md(todo)} |")
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--shc", required=True)
    ap.add_argument("--sh-errors", required=True, help="the trigger program of the definition errors "
                    "(tests/sh/frontend/error_catalogue.cpp, target sh_error_catalogue)")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--write")
    g.add_argument("--check")
    a = ap.parse_args()
    text = generate(os.path.abspath(a.shc), os.path.abspath(a.sh_errors))
    if a.write:
        open(a.write, "w").write(text)
        return 0
    old = open(a.check).read()
    if old != text:
        sys.stdout.writelines(difflib.unified_diff(old.splitlines(True), text.splitlines(True), a.check, "generated"))
        print("docs/errors.md is out of date: a message changed; review it and run scripts/gen-errors-doc.py --write")
        return 1
    print("docs/errors.md: every documented message is produced by its trigger")
    return 0


if __name__ == "__main__":
    sys.exit(main())
