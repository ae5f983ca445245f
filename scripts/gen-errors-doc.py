#!/usr/bin/env python3
"""Generates docs/errors.md: every user-facing error of the formats layer,
of shc, of the shading language's definitions and of the runtime (scenes,
the machine API, the C ABI), each with the trigger that produces it and the
exact message.

  gen-errors-doc.py --shc build/shc/shc \
      --sh-errors build/tests/sh/frontend/sh_error_catalogue \
      --runtime-errors build/tests/capi/smash_error_catalogue --write docs/errors.md
  gen-errors-doc.py --shc build/shc/shc \
      --sh-errors build/tests/sh/frontend/sh_error_catalogue \
      --runtime-errors build/tests/capi/smash_error_catalogue --check docs/errors.md

Every trigger is run for real (shc on a crafted input; the definition errors
by the trigger program tests/sh/frontend/error_catalogue.cpp, the runtime
errors by tests/capi/error_catalogue.cpp, which print `ID<TAB>message` per
trigger), so --check fails when a documented message is no longer what its
trigger produces.
"""
import argparse
import difflib
import html
import json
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
    "texture-coordinate-size": ("record", "`t[c(0)]`: a 2D texture looked up with 1 component, where `t` is a "
        "`ShTexture<T>`, whose target is chosen at run time (with `ShTexture2D` and the other targets in a type "
        "it does not compile: sh_compile_error_texture_coordinate_size)",
        "Give the texture as many coordinates as its dimensions (one more for a projective lookup)."),
    "discard-in-vertex-shader": ("record", "`discard(p(0))` in a level-0 shader",
        "Discard in the fragment shader (level 1)."),
    "begin-inside-begin": ("record", "`SH_BEGIN_SHADER` twice with no `SH_END_SHADER` between",
        "End each definition with `SH_END_SHADER` before beginning the next; the open one is abandoned."),
    "shader-level-out-of-range": ("record", "`SH_BEGIN_SHADER(2)`",
        "Use level 0 (vertex) or 1 (fragment)."),
    "end-without-begin": ("record", "`SH_END_SHADER` with no definition open",
        "Remove it, or add the missing `SH_BEGIN_SHADER(level)`."),
    "io-name-invalid": ("record", "`ShInputColor3f c(\"tab\\there\");` (a control character in a given name)",
        "Give a name of printable UTF-8 text (at most 4096 bytes), or none to use the variable's."),
    "io-name-duplicate": ("parse", "`ShInputColor3f a(\"rgb\");` and `ShInputColor3f b(\"rgb\");` in one definition",
        "Give each input (and each output) of a shader a distinct name, or none to use the variable's."),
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
    ("unknown optimization level", "params.cpp", "out", ["-O2"],
     "Give -O0 (without the optimizer) or -O1 (with it, the default)."),
]

# The runtime errors of libsmash, by the id the trigger program
# tests/capi/error_catalogue.cpp prints: (group, what triggers it, what to
# do). As for SH_ERRORS, the program's ids and these must be the same.
# Scene triggers change a scene that loads (phong.smb, with its manifest
# beside it; both textures as constants; a sphere) as shown.
RUNTIME_GROUPS = [
    ("scene", "Scenes",
     "A `smash::SceneError`, raised by `smash::load_scene` / `smash::parse_scene` (`shc render SCENE.json`, "
     "`docs/scene.md`). It reads `FILE: PATH: DETAIL`, where PATH is the JSON pointer of the value at fault (none "
     "for the file as a whole). Trigger: a scene `scene.json` that loads (it names `phong.smb`, which has its "
     "manifest beside it, gives both textures as constants and draws a sphere), changed as shown; files are shown "
     "by their basenames."),
    ("api", "The machine API (C++)",
     "A `smash::ApiError`, thrown by `smash::Context` and the `sm*` calls of `smash/sm.h` (on the calling "
     "thread's current context). The context stays usable. Trigger: the calls shown, on a context with "
     "`phong.smb` bound (as `\"phong.smb\"`) unless said otherwise."),
    ("capi", "The C ABI",
     "Every function of `smash.h` returns a status; the message is `smash_last_error(ctx)` (for a NULL or dead "
     "handle, and for calls with no context, the thread's: `smash_last_global_error()`). It begins with the "
     "function's name. After an error the context is usable, in the state it had before. Trigger: the calls "
     "shown, on a fresh context (`smash_context_create(NULL, &ctx)`); `load` stands for "
     "`smash_load(ctx, \"phong.smb\", NULL)`, which checks `phong.json` beside it."),
]
RUNTIME_ERRORS = {
    # ---- scenes
    "scene-malformed-json": ("scene", "the text `{\"artifact\": \"phong.smb\", }`",
        "Fix the JSON at the line and column named (no trailing commas, keys in double quotes)."),
    "scene-unreadable-json": ("scene", "the text `{\"resolution\": [1e999, 1]}`",
        "Write numbers a double can hold."),
    "scene-not-an-object": ("scene", "the text `[\"phong.smb\"]`",
        "Write the scene as a JSON object: `{\"artifact\": ..., \"geometry\": [...]}`."),
    "scene-duplicate-key": ("scene", "the text `{\"artifact\": \"phong.smb\", ..., \"artifact\": \"julia.smb\"}`",
        "Give each key once per object (JSON parsers differ on which copy wins; a scene refuses both)."),
    "scene-key-nul": ("scene", "a key `\"out\\u0000put\"` (a NUL in a key)",
        "Write keys without NUL or other control characters; the message shows them escaped."),
    "scene-unknown-key": ("scene", "`\"colour\": [1, 0, 0]` added",
        "Fix the spelling: the message lists the keys allowed at that place (`docs/scene.md` documents them)."),
    "scene-missing-artifact": ("scene", "`\"artifact\"` removed",
        "Name the `.smb` to render, relative to the scene file."),
    "scene-wrong-type": ("scene", "`\"artifact\": 42`",
        "Give the value the type the message names."),
    "scene-tolerance-negative": ("scene", "`\"tolerance\": {\"psnr\": -3}`",
        "Give each tolerance as the error (or the least PSNR, in dB) the render may have: a number >= 0 "
        "(`docs/scene.md`; `shc bench --pick` picks against it)."),
    "scene-artifact-not-found": ("scene", "`\"artifact\": \"sphere.smb\"`, which does not exist",
        "Fix the path (relative to the scene file's folder), or build the artifact first."),
    "scene-artifact-invalid": ("scene", "`\"artifact\": \"notes.smb\"`, a text file",
        "Name an artifact written by shc; the bracketed rule is described in `formats/SPEC.md` (see "
        "\"Artifact validation\" above)."),
    "scene-artifact-vertex-only": ("scene", "`\"artifact\": \"vertex_only.smb\"`, a valid artifact with a vertex "
        "level only",
        "Render an artifact with a fragment level (level 1)."),
    "scene-manifest-mismatch": ("scene", "`\"artifact\": \"other.smb\"`, beside which `other.json` describes "
        "another artifact",
        "Rebuild the pair (the `.smb` and the `.json` beside it) together, or remove the stale manifest."),
    "scene-manifest-field-mismatch": ("scene", "`\"artifact\": \"edited.smb\"`, beside which `edited.json` has "
        "the right SHA-256 but an attribute renamed",
        "Regenerate the manifest from the artifact (shc asm, shc build); a manifest is never edited by hand."),
    "scene-artifact-not-regular": ("scene", "`\"artifact\": \"fifo.smb\"`, a FIFO (named pipe)",
        "Name a regular file: a FIFO, device, socket or folder is never read (it could block or never end)."),
    "scene-unknown-attribute": ("scene", "`\"attributes\": {\"light_colour\": [1, 1, 1]}`",
        "Use an attribute the message lists (`shc info` lists them too)."),
    "scene-hidden-attribute": ("scene", "`\"attributes\": {\"inverse(modelview)\": [16 values]}`",
        "Set the attributes it is computed from (here `modelview`) instead."),
    "scene-attribute-value-count": ("scene", "`\"attributes\": {\"light_color\": [1, 1]}`",
        "Give as many values as the attribute has components."),
    "scene-matrix-value-count": ("scene", "`\"attributes\": {\"perspective\": [12 values]}`",
        "Give a matrix attribute 16 values row-major (12 for an affine one), rows of 4, or matrix helpers."),
    "scene-attribute-value-type": ("scene", "`\"attributes\": {\"light_color\": \"white\"}`",
        "Give a number, an array of numbers, or matrix helpers (for matrices)."),
    "scene-number-out-of-range": ("scene", "`\"attributes\": {\"phong_exp\": 1e39}`",
        "Give a value within the range of a 32-bit float (about 3.4e38)."),
    "scene-helper-on-tuple": ("scene", "`\"attributes\": {\"light_position\": {\"translate\": [0, 0, 5]}}`",
        "Give a tuple its components as numbers; helpers build matrices."),
    "scene-unknown-matrix-step": ("scene", "`\"attributes\": {\"modelview\": {\"shear\": [1, 0, 0]}}`",
        "Use one of the steps the message lists."),
    "scene-matrix-step-keys": ("scene", "`\"modelview\": {\"translate\": [0, 0, -5], \"scale\": 2}`",
        "Give one step per object, and several steps as a list: `[{\"translate\": ...}, {\"scale\": 2}]`."),
    "scene-lookat-missing-key": ("scene", "`\"modelview\": {\"lookat\": {\"eye\": [0, 0, 5], \"center\": [0, 0, 0]}}`",
        "Give `eye`, `center` and `up`."),
    "scene-lookat-no-direction": ("scene", "a `lookat` whose `eye` and `center` are both `[0, 0, 5]`",
        "Put the eye somewhere else than the point it looks at."),
    "scene-rotate-angle": ("scene", "`\"modelview\": {\"rotate\": {\"axis\": [0, 1, 0]}}`",
        "Give the angle as `degrees` or as `radians` (one of them)."),
    "scene-rotate-zero-axis": ("scene", "a `rotate` with `\"axis\": [0, 0, 0]`",
        "Give a nonzero axis."),
    "scene-perspective-fovy": ("scene", "`\"perspective\": {\"perspective\": {\"fovy\": 180, \"near\": 0.1, "
        "\"far\": 10}}`",
        "Give the vertical field of view in degrees, above 0 and below 180."),
    "scene-perspective-planes": ("scene", "a `perspective` with `\"near\": 10, \"far\": 1`",
        "Give 0 < near < far."),
    "scene-unknown-texture": ("scene", "`\"textures\": {\"phong_kx\": {\"constant\": [1, 1, 1]}}` added",
        "Use a texture the message lists."),
    "scene-texture-not-given": ("scene", "the texture `phong_ks` removed",
        "Give every texture the program samples, from a file or procedural, as the message shows."),
    "scene-texture-sources": ("scene", "`\"phong_kd\": {\"checkerboard\": {}, \"gradient\": {}}`",
        "Give one of `file`, `checkerboard`, `gradient` or `constant`."),
    "scene-texture-target": ("scene", "`\"target\": \"cube\"` added to `phong_kd`",
        "Leave `target` out, or give the target the program samples."),
    "scene-texture-file-not-found": ("scene", "`\"phong_kd\": {\"file\": \"wood.png\"}`, which does not exist",
        "Fix the path (relative to the scene file's folder)."),
    "scene-texture-not-regular": ("scene", "`\"phong_kd\": {\"file\": \"/dev/zero\"}`",
        "Name an image file; devices, FIFOs and folders are never read."),
    "scene-texture-format": ("scene", "`\"phong_kd\": {\"file\": \"notes.png\"}`, a text file",
        "Convert the image to PNG, TIFF or OpenEXR (JPEG, Radiance HDR and PFM are read too); other formats are refused "
        "by their first bytes, whatever the extension."),
    "scene-texture-header-lies": ("scene", "`\"phong_kd\": {\"file\": \"lie.png\"}`, a 65-byte PNG whose header "
        "claims 8192x8192 RGBA texels",
        "Write the image again: it is truncated, or its header lies. Nothing was allocated for the texels it claims."),
    "scene-bad-enum-value": ("scene", "`\"sampler\": {\"wrap\": \"repeated\"}` added to `phong_kd`",
        "Use one of the names the message lists (the same for filters, depth tests, cull modes, ...)."),
    "scene-texture-color-channels": ("scene", "a `checkerboard` with `\"colors\": [[1, 1, 1], [0, 0, 0, 1]]`",
        "Give every color of a texture the same number of components."),
    "scene-missing-geometry": ("scene", "`\"geometry\"` removed",
        "List the shapes to draw, e.g. `[{\"sphere\": {}}]`."),
    "scene-unknown-shape": ("scene", "`\"geometry\": [{\"teapot\": {}}]`",
        "Use one of the shapes the message lists; an OBJ file for other meshes."),
    "scene-shape-parameter-range": ("scene", "`\"geometry\": [{\"sphere\": {\"slices\": 2}}]`",
        "Give a whole number in the range the message names."),
    "scene-torus-radii": ("scene", "`\"geometry\": [{\"torus\": {\"major\": 0.5, \"minor\": 1}}]`",
        "Give a tube radius (`minor`) above 0 and below the ring radius (`major`)."),
    "scene-too-many-vertices": ("scene", "`\"geometry\": [{\"plane\": {\"n\": 4096}}]`",
        "Use fewer segments (`docs/limits.md`), or an OBJ file."),
    "scene-obj-not-found": ("scene", "`\"geometry\": [{\"obj\": \"bunny.obj\"}]`, which does not exist",
        "Fix the path (relative to the scene file's folder)."),
    "scene-mesh-array-missing": ("scene", "`\"geometry\": [{\"obj\": \"triangle.obj\"}]`, an OBJ file with "
        "positions only",
        "Draw a mesh that has the arrays the program's inputs read (an OBJ file with `vt` and `vn`), or map the "
        "inputs to other arrays with `\"inputs\"`."),
    "scene-obj-not-regular": ("scene", "`\"geometry\": [{\"obj\": \"fifo.obj\"}]`, a FIFO (named pipe)",
        "Name a regular OBJ file."),
    "scene-inputs-count": ("scene", "`\"inputs\": [\"uv\", \"position\"]`",
        "Name one mesh array per level-0 input, in order (or leave `\"inputs\"` out: `\"auto\"`)."),
    "scene-inputs-array-name": ("scene", "`\"inputs\": [\"uv\", \"normal\", \"vertex\"]`",
        "Use one of the mesh arrays the message lists."),
    "scene-resolution": ("scene", "`\"resolution\": 512`",
        "Give `[width, height]`."),
    "scene-resolution-budget": ("scene", "`\"resolution\": [16384, 16384]` (or `shc render --size 16384x16384`)",
        "Render at most 8192 x 8192 pixels, or raise the budget (`shc render --budget scene_pixels=N`; "
        "docs/limits.md, \"Budgets\")."),
    "scene-texture-budget": ("scene", "a 16384 x 16384 RGBA `f32` checkerboard (4 GiB)",
        "Use smaller or fewer textures (2 GiB in all with their MIP chains), or raise the budget "
        "(`shc render --budget scene_texture_bytes=N`; docs/limits.md, \"Budgets\")."),
    "scene-set-value-count": ("scene", "`shc render --set light_color=[1,2]` (`smash::set_scene_attribute`)",
        "Give the value the scene's `\"attributes\"` would hold: here 3 numbers."),
    "scene-set-syntax": ("scene", "`shc render --set phong_exp` (no `=`)",
        "Write `--set NAME=VALUE`."),
    "scene-set-value-text": ("scene", "`shc render --set phong_exp=bright`",
        "Give numbers (`0.5`, `1,0,0`) or JSON (`[1,0,0]`, matrix helpers)."),
    "scene-clear-value-count": ("scene", "`\"clear\": [0, 0]`",
        "Give an RGB or RGBA color."),
    "scene-precision": ("scene", "`\"precision\": \"double\"`",
        "Use one of the precision modes the message lists."),
    "scene-threads": ("scene", "`\"threads\": 100`",
        "Give 0 (every core) to 64."),
    "scene-file-not-found": ("scene", "`smash::load_scene(\"missing.json\")`, which does not exist",
        "Check the path of the scene file."),
    # ---- the C++ API
    "scene-file-not-regular": ("scene", "`smash::load_scene(\"fifo.json\")`, a FIFO (named pipe)",
        "Name a regular file; a FIFO, device or folder is refused before anything is read."),
    "scene-output-outside": ("scene", "`\"output\": \"../victim/important.png\"` in `scenes/scene.json`, then "
        "`smash::check_output_inside_scene_folder(scene)` (what `shc render` does without `-o`)",
        "Name the image on the command line (`shc render -o OUT`), or pass `--allow-output-outside` to trust the "
        "scene (docs/scene.md, \"Where a scene writes\")."),
    "api-no-current-context": ("api", "`smBegin(SM_TRIANGLES)` with no `smMakeCurrent` on the thread",
        "Call `smMakeCurrent(&context)` on each thread before its `sm*` calls."),
    "api-no-program": ("api", "`smBegin(SM_TRIANGLES)` on a context with no program bound",
        "Bind an artifact first (`Context::bind_program`)."),
    "api-unknown-primitive": ("api", "`smBegin(SmPrimitive(7))`",
        "Use `SM_TRIANGLES`, `SM_TRIANGLE_STRIP` or `SM_TRIANGLE_FAN`."),
    "api-null-pointer": ("api", "`smVertex3fv(nullptr)` between `smBegin` and `smEnd`",
        "Pass a pointer to the values."),
    "api-unknown-attribute": ("api", "`ctx.set_attribute(\"light_colour\", {1, 1, 1})`",
        "Use a name the artifact declares (`shc info` lists them)."),
    "api-hidden-attribute": ("api", "`ctx.set_attribute(\"inverse(modelview)\", 16 values)`",
        "Set the attributes it is computed from (here `modelview`)."),
    "api-attribute-value-count": ("api", "`ctx.set_attribute(\"light_color\", {1, 1})`",
        "Give as many values as the attribute has components."),
    "api-matrix-value-count": ("api", "`ctx.set_attribute(\"perspective\", 9 values)`",
        "Give 16 values row-major (12 for an affine matrix)."),
    "api-unknown-texture": ("api", "`ctx.bind_texture(\"phong_kx\", texture)`",
        "Use a texture name the artifact declares."),
    "api-texture-target": ("api", "`ctx.bind_texture(\"phong_kd\", a 3D texture)`",
        "Bind a texture of the target the program samples."),
    "api-framebuffer-size": ("api", "`ctx.set_framebuffer(0, 480)` (no program needed)",
        "Give a width and a height from 1 to 16384."),
    "api-memory-budget": ("api", "`ctx.set_framebuffer(16384, 16384)` with the depth test on (no program needed): "
        "a `smash::BudgetExceeded`",
        "Render a smaller image, or raise `ContextOptions::memory_budget` (docs/limits.md, \"Budgets\"); nothing "
        "was allocated."),
    "api-draw-instruction-budget": ("api", "a draw with `ContextOptions::draw_instruction_budget = 10`: a "
        "`smash::BudgetExceeded`",
        "Raise `ContextOptions::draw_instruction_budget`, or draw fewer pixels or a cheaper program; the "
        "framebuffer holds a partial image."),
    "api-draw-cancelled": ("api", "a draw whose `ContextOptions::progress` returns false: a `smash::DrawCancelled`",
        "The host asked for it; clear or redraw (the framebuffer holds a partial image)."),
    "api-no-framebuffer": ("api", "`smBegin(SM_TRIANGLES); smEnd();` with no framebuffer set",
        "Call `set_framebuffer` before drawing."),
    "api-no-fragment-level": ("api", "`smBegin(SM_TRIANGLES); smEnd();` with `vertex_only.smb` (a vertex level "
        "only) bound",
        "Bind an artifact with a fragment level."),
    "api-begin-inside-begin": ("api", "`smBegin` twice with no `smEnd` between",
        "End each primitive with `smEnd` before beginning the next."),
    "api-end-without-begin": ("api", "`smEnd()` with no `smBegin`",
        "Remove it, or add the missing `smBegin`."),
    "api-param-outside-begin": ("api", "`smTexCoord2fv(uv)` with no `smBegin`",
        "Send vertex parameters between `smBegin` and `smEnd`."),
    "api-bind-inside-begin": ("api", "`ctx.bind_program(...)` between `ctx.begin(...)` and `ctx.end()`",
        "Bind programs between primitives."),
    "api-vertex-parameter-count": ("api", "`smVertex3fv(p)` alone, in debug mode (`ContextOptions::debug`)",
        "Send every input the vertex program declares, in order, before the position (`smVertex*`)."),
    "api-vertex-parameter-semantic": ("api", "`smColor3fv(c); smNormal3fv(n); smVertex3fv(p);` in debug mode, "
        "where the first input is a texture coordinate",
        "Send each parameter with the call of its declared type (here `smTexCoord2fv`), or with `smParam*fv`."),
    "api-index-past-end": ("api", "`ctx.draw_elements(...)` with 3 vertices per array and the index 3",
        "Keep every index below the number of vertices in the arrays."),
    # ---- the C ABI
    "capi-null-handle": ("capi", "`smash_set_framebuffer(NULL, 64, 64)`",
        "Pass the context from `smash_context_create` (and check that call's status)."),
    "capi-destroyed-handle": ("capi", "`smash_set_framebuffer(ctx, 64, 64)` after `smash_context_destroy(ctx)`",
        "Use handles only until they are destroyed; create a new context."),
    "capi-wrong-kind-handle": ("capi", "a texture handle passed as the context of `smash_set_framebuffer`",
        "Pass a handle of the kind the function takes."),
    "capi-null-argument": ("capi", "`smash_load(ctx, NULL, NULL)`",
        "Pass the argument the message names."),
    "capi-bad-enum-value": ("capi", "`smash_set_depth_test(ctx, 9)`",
        "Use a value of the enum listed in `smash.h`."),
    "capi-smb-not-found": ("capi", "`smash_load(ctx, \"sphere.smb\", NULL)`, which does not exist",
        "Check the path (relative to the working directory)."),
    "capi-smb-malformed": ("capi", "`smash_load(ctx, \"notes.smb\", NULL)`, a text file",
        "Load an artifact written by shc; the bracketed rule is described in `formats/SPEC.md`."),
    "capi-manifest-not-found": ("capi", "`smash_load(ctx, \"phong.smb\", \"phong-manifest.json\")`, which does "
        "not exist",
        "Pass the manifest written with the artifact, or NULL to use the `.json` beside it when there is one."),
    "capi-manifest-malformed": ("capi", "`smash_load(ctx, \"phong.smb\", \"broken.json\")`, holding `{ not json`",
        "Pass the manifest shc wrote (rebuild the pair)."),
    "capi-manifest-mismatch": ("capi", "`smash_load(ctx, \"phong.smb\", \"julia.json\")`",
        "Pass the manifest written together with the artifact (rebuild both)."),
    "capi-manifest-field-mismatch": ("capi", "`smash_load(ctx, \"edited.smb\", NULL)`, beside which "
        "`edited.json` has the right SHA-256 but an attribute renamed",
        "Regenerate the manifest from the artifact (rebuild both); never edit a manifest."),
    "capi-smb-not-regular": ("capi", "`smash_load(ctx, \"fifo.smb\", NULL)`, a FIFO (named pipe)",
        "Pass the path of a regular file."),
    "capi-context-busy": ("capi", "`smash_set_cull(ctx, SMASH_CULL_BACK)` while another thread is inside "
        "`smash_draw_elements(ctx, ...)`",
        "Calls on one context must not overlap: wait for the other call to return (or give each thread its own "
        "context). Nothing was changed; the message is the calling thread's (`smash_last_global_error`)."),
    "capi-limit-exceeded": ("capi", "`smash_set_limit(ctx, \"max_file_bytes\", 64)`, then `load`",
        "If the file is trusted, raise the limit the message names with `smash_set_limit` (`docs/limits.md` lists "
        "the limits); otherwise refuse the file."),
    "capi-unknown-limit": ("capi", "`smash_set_limit(ctx, \"max_instruction\", 10)`",
        "Use a name the message lists (`smash_limit_name` enumerates them; they are the names of "
        "`shc --limit`)."),
    "capi-limit-value": ("capi", "`smash_set_limit(ctx, \"max_temps\", 0)`",
        "Give a value in the range the message names."),
    "capi-no-program": ("capi", "`smash_set_attribute(ctx, \"light_color\", v, 3)` before any `smash_load`",
        "Load an artifact first; check `smash_load`'s status."),
    "capi-unknown-attribute": ("capi", "`load`, then `smash_set_attribute(ctx, \"light_colour\", v, 3)`",
        "Use a name the message lists (`smash_attribute_info` enumerates them)."),
    "capi-hidden-attribute": ("capi", "`load`, then `smash_set_attribute(ctx, \"inverse(modelview)\", v, 16)`",
        "Set the attributes it is computed from (`smash_attribute_info` reports `hidden`)."),
    "capi-attribute-value-count": ("capi", "`load`, then `smash_set_attribute(ctx, \"light_color\", v, 4)`",
        "Pass the value count `smash_attribute_info` reports."),
    "capi-matrix-value-count": ("capi", "`load`, then `smash_set_attribute(ctx, \"modelview\", v, 9)`",
        "Pass 16 values row-major (12 for an affine matrix)."),
    "capi-attribute-buffer-small": ("capi", "`load`, then `smash_get_attribute(ctx, \"perspective\", v, 4, &n)`",
        "Query the count first (`out` NULL, `capacity` 0) and pass a buffer that large."),
    "capi-unknown-texture": ("capi", "`load`, then `smash_bind_texture(ctx, \"phong_kx\", tex, NULL)`",
        "Use a name the message lists (`smash_texture_binding_info` enumerates them)."),
    "capi-texture-target": ("capi", "`load`, then `smash_bind_texture(ctx, \"phong_kd\", tex, NULL)` with a 1D "
        "texture",
        "Bind a texture of the target `smash_texture_binding_info` reports."),
    "capi-texture-file-not-found": ("capi", "`smash_texture_load(\"wood.png\", SMASH_TEXTURE_2D, &tex)`, which "
        "does not exist",
        "Check the path of the image."),
    "capi-texel-count": ("capi", "`smash_texture_write(tex, v, 4)` on a 2x2 texture of 3 channels",
        "Pass width x height x depth x channels values."),
    "capi-framebuffer-size": ("capi", "`smash_set_framebuffer(ctx, 64, 0)`",
        "Give a width and a height from 1 to 16384."),
    "capi-draw-without-program": ("capi", "`smash_draw_arrays(...)` before any `smash_load`",
        "Load an artifact first."),
    "capi-draw-without-framebuffer": ("capi", "`load`, then `smash_draw_arrays(...)` with no framebuffer",
        "Call `smash_set_framebuffer` before drawing."),
    "capi-draw-array-count": ("capi", "`load`, then `smash_draw_arrays(ctx, SMASH_TRIANGLES, 2, ...)`",
        "Pass one array per input of the vertex program, the position last."),
    "capi-draw-components": ("capi", "`load`, then `smash_draw_arrays(...)` with `components[1] = 5`",
        "Give each array 1 to 4 components per vertex."),
    "capi-draw-index-range": ("capi", "`load`, then `smash_draw_elements(...)` with 3 vertices and the index 3",
        "Keep every index below `vertex_count`."),
    "capi-instruction-budget": ("capi", "`load`, `smash_set_instruction_budget(ctx, 4)`, then a draw",
        "Raise the budget (`smash_set_instruction_budget`) if the program is meant to run longer; otherwise fix "
        "the loop that never ends."),
    "capi-memory-budget": ("capi", "`smash_set_depth_test(ctx, SMASH_DEPTH_LESS)`, then "
        "`smash_set_framebuffer(ctx, 16384, 16384)`",
        "Render a smaller image, or raise the budget (`smash_set_budget(ctx, \"memory_bytes\", N)`; "
        "docs/limits.md, \"Budgets\"). Nothing was allocated."),
    "capi-draw-instruction-budget": ("capi", "`load`, `smash_set_budget(ctx, \"draw_instructions\", 10)`, then a "
        "draw",
        "Raise the budget (`smash_set_budget(ctx, \"draw_instructions\", N)`), or draw fewer pixels or a cheaper "
        "program; the framebuffer holds a partial image."),
    "capi-draw-cancelled": ("capi", "`load`, a progress callback (`smash_set_progress_callback`) that returns 1, "
        "then a draw",
        "The callback asked for it; clear or redraw (the framebuffer holds a partial image)."),
    "capi-unknown-budget": ("capi", "`smash_set_budget(ctx, \"memory\", 1 << 30)`",
        "Use a name the message lists (`smash_budget_name` enumerates them)."),
    "capi-budget-range": ("capi", "`smash_set_budget(ctx, \"memory_bytes\", 0)`",
        "Give a value in the range the message names."),
    "capi-engine-unavailable": ("capi", "`load`, `smash_set_engine(ctx, SMASH_ENGINE_NATIVE)`, then a draw",
        "Build the program's native code (`shc native ARTIFACT.smb`, or `shc build`) into the per-user cache, or "
        "choose `SMASH_ENGINE_AUTO` (native code where it exists, else the interpreter) or "
        "`SMASH_ENGINE_INTERPRETER` (`smash_set_engine`; docs/native.md). The framebuffer is left as it was."),
    "capi-read-framebuffer-size": ("capi", "`smash_read_framebuffer(ctx, buf, 64 * 48 * 3)` on a 64x48 framebuffer",
        "Pass exactly width x height x 4 bytes (floats for `smash_read_framebuffer_float`)."),
    "capi-read-without-framebuffer": ("capi", "`smash_read_framebuffer_float(ctx, buf, 16)` with no framebuffer",
        "Call `smash_set_framebuffer` (and draw) first."),
    "capi-image-channels": ("capi", "`smash_write_image_channels(ctx, \"out.png\", 2)`",
        "Write 3 (RGB) or 4 (RGBA) channels."),
    "capi-scene-not-found": ("capi", "`smash_render_scene(ctx, \"scene-missing.json\", 0, 0)`, which does not exist",
        "Check the path of the scene file (relative to the working directory)."),
    "capi-scene-invalid": ("capi", "`smash_render_scene(ctx, \"capi-scene.json\", 0, 0)`, a scene with the key "
        "`\"cul\"`", "Fix the scene at the JSON path the message names (the section Scenes lists every such error)."),
    "capi-scene-size": ("capi", "`smash_render_scene(ctx, \"capi-scene.json\", 64, 0)`",
        "Give both width and height, or both 0 for the scene's resolution."),
}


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


def generate(shc, sh_errors, runtime_errors):
    out = []
    work = tempfile.mkdtemp(prefix="errors-doc-")
    try:
        golden = open(os.path.join(ROOT, "tests/golden/phong.smb"), "rb").read()

        out.append("# Errors\n")
        out.append("Every user-facing error of the artifact format, of `shc`, of shader definitions and of the runtime")
        out.append("(scenes, the machine API, the C ABI), with the input that triggers it and the exact message.")
        out.append("Generated by `scripts/gen-errors-doc.py`;")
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
        os.mkfifo(os.path.join(work, "fifo.smb"))
        # edited.json: the manifest of edited.smb with its hash kept and an attribute renamed.
        subprocess.run([shc, "asm", os.path.join(ROOT, "examples/asm/phong.sasm"), "-o", "edited.smb"], cwd=work,
                       check=True, capture_output=True)
        with open(os.path.join(work, "edited.json")) as f:
            edited = json.load(f)
        edited["attributes"][2]["name"] = "light_colour"
        with open(os.path.join(work, "edited.json"), "w") as f:
            json.dump(edited, f, indent=2)
        # provenance.json: a manifest whose provenance (formats/manifest.h) holds a malformed hash.
        edited["provenance"] = {"sources": [{"file": "shaders.cpp", "sha256": "not-a-hash"}], "params": [],
                                "target": None, "options": ["-O1"], "toolchain": {"libsh": "0.1.0"}}
        with open(os.path.join(work, "provenance.json"), "w") as f:
            json.dump(edited, f, indent=2)
        for rule, args, todo in [
            ("manifest-hash-mismatch", ["validate", "phong.smb", "--manifest", "julia.json"], WHAT_TO_DO["manifest"]),
            ("manifest-json", ["validate", "other.smb", "--manifest", "broken.json"], WHAT_TO_DO["manifest"]),
            ("file-write", ["asm", os.path.join(ROOT, "examples/asm/phong.sasm"), "-o", "no/such/dir/x.smb"],
             WHAT_TO_DO["file"]),
            ("file-not-regular", ["validate", "fifo.smb"],
             "Name a regular file: a FIFO, device, socket or folder is never read (it could block forever)."),
            ("manifest-field-mismatch", ["validate", "edited.smb"],
             "Regenerate the manifest from the artifact (shc asm, shc build); never edit it by hand."),
            ("manifest-field", ["info", "provenance.json"],
             "Regenerate the manifest (shc build writes the provenance); never edit it by hand."),
        ]:
            msg = run(shc, args, work)
            shown = " ".join("ROOT/" + os.path.relpath(a, ROOT) if a.startswith(ROOT) else a for a in args)
            out.append(f"| {rule} | `shc {shown}` | `{md(msg)}` | {todo} |")

        out.extend(trace_section(shc, work))
        out.extend(sh_sections(sh_errors))
        out.extend(compile_fail_section())
        out.extend(build_section(shc, work))
        out.extend(runtime_sections(runtime_errors))
    finally:
        shutil.rmtree(work)
    return "\n".join(out) + "\n"


def trace_section(shc, work):
    """shc trace's own errors (docs/debugging.md), on the Julia scene of examples/scenes with its artifact."""
    subprocess.run([shc, "asm", os.path.join(ROOT, "examples/asm/julia.sasm"), "-o", "julia.smb"], cwd=work,
                   check=True, capture_output=True)
    with open(os.path.join(ROOT, "examples/scenes/julia.json")) as f:
        scene = json.load(f)
    scene["artifact"] = "julia.smb"
    scene["resolution"] = [64, 64]
    del scene["output"]
    with open(os.path.join(work, "julia-scene.json"), "w") as f:
        json.dump(scene, f)
    out = ["\n## shc trace\n",
           "Trigger: `shc trace julia-scene.json ...` (the Julia scene of `examples/scenes/julia.json` at 64x64) "
           "with the arguments shown. What to do: give what the message asks for (docs/debugging.md).\n",
           "| arguments | message |", "| --- | --- |"]
    for args in (["julia-scene.json"], ["julia-scene.json", "--pixel", "5", "--json"],
                 ["julia-scene.json", "--pixel", "64,3"], ["julia-scene.json", "--vertex", "4"],
                 ["julia-scene.json", "--pixel", "3,3", "--json", "--source"]):
        out.append(f"| `{md(' '.join(args[1:]))}` | `{md(run(shc, ['trace'] + args, work))}` |")
    return out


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


def compile_fail_section():
    """The language's compile-time errors: one file per mistake in
    tests/sh/compile_fail, each checked by the test sh_compile_error_NAME."""
    folder = os.path.join(ROOT, "tests/sh/compile_fail")
    out = ["\n### Compile-time errors (C++)\n"]
    out.append("Size mismatches do not compile; the compiler's first error is the language's `static_assert`")
    out.append("message (GCC 12: `static assertion failed: sh: ...`), and its `required from here` note names the")
    out.append("line. Each row is a file of `tests/sh/compile_fail/`, compiled by the test `sh_compile_error_NAME`,")
    out.append("which checks the first error.\n")
    out.append("| test | mistake | first error contains | what to do |")
    out.append("| --- | --- | --- | --- |")
    for name in sorted(f for f in os.listdir(folder) if f.endswith(".cpp")):
        with open(os.path.join(folder, name), encoding="utf-8") as f:
            lines = f.read().splitlines()
        mistake = lines[0].removeprefix("// ").rstrip(".")
        first = next(l for l in lines if l.startswith("// first error: ")).removeprefix("// first error: ")
        todo = next((l.removeprefix("// fix: ") for l in lines if l.startswith("// fix: ")), "")
        out.append(f"| sh_compile_error_{name[:-4]} | {md(mistake)} | `{md(first)}` | {md(todo)} |")
    return out


def runtime_sections(runtime_errors):
    """Scenes, the C++ API and the C ABI, from the trigger program's lines:
    `ID<TAB>message`, or `ID<TAB>STATUS<TAB>message` for the C ABI."""
    # A cache folder that does not exist: the native engine's refusal then
    # reads the same on every machine.
    env = dict(os.environ, SMASH_NATIVE_CACHE="/nonexistent/smash-native-cache")
    p = subprocess.run([runtime_errors, ROOT], capture_output=True, text=True, env=env)
    if p.returncode != 0:
        raise SystemExit(f"{runtime_errors} failed (exit {p.returncode}):\n{p.stderr}")
    printed = {}
    for line in p.stdout.splitlines():
        ident, _, rest = line.partition("\t")
        status = None
        if RUNTIME_ERRORS.get(ident, ("",))[0] == "capi":
            status, _, rest = rest.partition("\t")
        printed[ident] = (status, rest.replace("\\n", "\n"))
    unknown = sorted(set(printed) - set(RUNTIME_ERRORS))
    missing = sorted(set(RUNTIME_ERRORS) - set(printed))
    if unknown or missing:
        raise SystemExit("the trigger program and RUNTIME_ERRORS in scripts/gen-errors-doc.py differ:"
                         + "".join(f"\n  printed but not described: {i}" for i in unknown)
                         + "".join(f"\n  described but not printed: {i}" for i in missing))
    out = []
    for group, title, intro in RUNTIME_GROUPS:
        out.append(f"\n## {title}\n")
        out.append(intro + "\n")
        if group == "capi":
            out.append("| id | trigger | status | message | what to do |")
            out.append("| --- | --- | --- | --- | --- |")
        else:
            out.append("| id | trigger | message | what to do |")
            out.append("| --- | --- | --- | --- |")
        for ident, (status, msg) in printed.items():
            g, trigger, todo = RUNTIME_ERRORS[ident]
            if g != group:
                continue
            if group == "capi":
                out.append(f"| {ident} | {md(trigger)} | `{status}` | {code_lines(msg)} | {md(todo)} |")
            else:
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
    ap.add_argument("--runtime-errors", required=True, help="the trigger program of the runtime errors: scenes, "
                    "the C++ API, the C ABI (tests/capi/error_catalogue.cpp, target smash_error_catalogue)")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--write")
    g.add_argument("--check")
    a = ap.parse_args()
    text = generate(os.path.abspath(a.shc), os.path.abspath(a.sh_errors), os.path.abspath(a.runtime_errors))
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
