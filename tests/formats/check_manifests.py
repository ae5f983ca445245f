#!/usr/bin/env python3
"""Validate SMASH manifests against formats/manifest.schema.json.

usage: check_manifests.py SCHEMA FILE_OR_DIR...

Every *.json file named, and every *.json file under a named directory
(recursively), is checked with jsonschema's Draft 2020-12 validator. Prints
one line per file and a final "N passed, M failed" line; exits 1 if any file
fails or if no file was found, 2 on bad usage or a bad schema.
"""
import json
import os
import sys

try:
    import jsonschema
except ImportError:  # pragma: no cover
    sys.exit("check_manifests.py: the jsonschema module is missing (apt install python3-jsonschema)")


def collect(paths):
    files = []
    for p in paths:
        if os.path.isdir(p):
            for root, dirs, names in os.walk(p):
                dirs.sort()
                files.extend(os.path.join(root, n) for n in sorted(names) if n.endswith(".json"))
        else:
            files.append(p)
    return files


def reject_constant(name):
    # Python's json accepts NaN and Infinity; JSON (and the manifest) does not.
    raise ValueError(f"{name} is not JSON; non-finite values are written as \"inf\", \"-inf\", \"nan\"")


def error_path(err):
    return "/" + "/".join(str(x) for x in err.absolute_path)


def main(argv):
    if len(argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    try:
        with open(argv[1], encoding="utf-8") as f:
            schema = json.load(f)
        jsonschema.Draft202012Validator.check_schema(schema)
    except (OSError, ValueError, jsonschema.SchemaError) as e:
        print(f"{argv[1]}: bad schema: {e}", file=sys.stderr)
        return 2
    validator = jsonschema.Draft202012Validator(schema)

    passed = failed = 0
    for path in collect(argv[2:]):
        try:
            with open(path, encoding="utf-8") as f:
                doc = json.load(f, parse_constant=reject_constant)
        except (OSError, ValueError) as e:
            print(f"FAIL {path}: {e}")
            failed += 1
            continue
        errors = sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path))
        if errors:
            failed += 1
            print(f"FAIL {path}: {len(errors)} error(s)")
            for e in errors[:10]:
                print(f"  {error_path(e)}: {e.message}")
        else:
            passed += 1
            print(f"ok   {path}")
    print(f"{passed} passed, {failed} failed")
    if passed + failed == 0:
        print("check_manifests.py: no manifest (*.json) found", file=sys.stderr)
        return 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
