#!/usr/bin/python3
"""Validates ringtune outputs against the JSON Schemas in schemas/ (draft 2020-12).

validate_json.py SCHEMA_DIR [--schema NAME] [--lines] FILE...

Without --schema, a file's schema is chosen by its "schema" field (ringtune.pareto/1 ->
pareto.schema.json, ...). --lines validates every line of a JSON-lines file (the stdout of
`evaluate --stdin`). Exit 0 if every file is valid, 1 if one is not (each error is printed),
2 if the validator cannot run: python3-jsonschema missing is a failure, never a skip.
"""
import json
import pathlib
import sys

try:
    import jsonschema
    from jsonschema import Draft202012Validator, RefResolver
except ImportError as e:  # pragma: no cover - the point is that this fails loudly
    print("validate_json.py: cannot import jsonschema (apt-get install python3-jsonschema): %s" % e,
          file=sys.stderr)
    sys.exit(2)

BY_FIELD = {
    "ringtune.pareto/1": "pareto.schema.json",
    "ringtune.compare/1": "compare.schema.json",
    "ringtune.evaluate/1": "evaluate.schema.json",
    "ringtune.simulate/1": "simulate.schema.json",
    "ringtune.scenarios/1": "scenarios.schema.json",
    "ringtune.sensitivity/1": "sensitivity.schema.json",
    "ringtune.verify/1": "verify.schema.json",
}


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    schema_dir = pathlib.Path(argv[0])
    args = argv[1:]
    forced = None
    lines = False
    files = []
    i = 0
    while i < len(args):
        if args[i] == "--schema":
            forced = args[i + 1]
            i += 2
        elif args[i] == "--lines":
            lines = True
            i += 1
        else:
            files.append(args[i])
            i += 1
    schemas = {}
    store = {}
    for p in sorted(schema_dir.glob("*.schema.json")):
        doc = json.loads(p.read_text())
        Draft202012Validator.check_schema(doc)  # a broken schema is an error too
        schemas[p.name] = doc
        store[doc["$id"]] = doc
    if not schemas:
        print("validate_json.py: no schemas in %s" % schema_dir, file=sys.stderr)
        return 2
    bad = 0
    checked = 0
    for f in files:
        text = pathlib.Path(f).read_text()
        docs = [json.loads(l) for l in text.splitlines() if l.strip()] if lines else [json.loads(text)]
        if lines and not docs:
            print("%s: no lines to validate" % f, file=sys.stderr)
            bad += 1
        for n, doc in enumerate(docs, 1):
            name = forced or BY_FIELD.get(doc.get("schema") if isinstance(doc, dict) else None)
            if name is None:
                print("%s: no \"schema\" field naming a known report; pass --schema" % f, file=sys.stderr)
                bad += 1
                continue
            if name not in schemas:
                print("%s: no schema %s in %s" % (f, name, schema_dir), file=sys.stderr)
                return 2
            resolver = RefResolver(base_uri=schemas[name]["$id"], referrer=schemas[name], store=store)
            validator = Draft202012Validator(schemas[name], resolver=resolver)
            errors = sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path))
            where = "%s line %d" % (f, n) if lines else f
            for e in errors[:10]:
                print("%s: %s: %s (schema %s)" % (where, "/".join(map(str, e.absolute_path)) or "(root)",
                                                 e.message[:300], name), file=sys.stderr)
            bad += 1 if errors else 0
            checked += 1
    print("validate_json.py: %d documents checked, %d invalid" % (checked, bad))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
