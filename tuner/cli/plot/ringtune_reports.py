"""Strict reading of ringtune's JSON reports, shared by ringtune_plot.py and the Python package
(which ships a copy as ringtune/_reports.py).

A report is read as the ringtune CLI reads JSON: at most 64 MiB (a bounded read, so /dev/zero
is refused too), no key repeated in one object, no NaN or Infinity, at most 64 levels of
nesting. It is then validated against the repository's JSON schema of its kind
(schemas/*.schema.json, with python3-jsonschema) and against the rules a schema cannot state
(every objective of "objectives" in every point). Every refusal is a ReportError whose message
names the file, the field (its JSON path), the value and the rule, on one line.
"""

import json
import os
import stat

try:
    import jsonschema
except ImportError as exc:  # pragma: no cover - depends on the machine
    jsonschema = None
    JSONSCHEMA_ERROR = str(exc)

MAX_BYTES = 64 << 20  # the C++ readers' limit (kMaxJsonInputBytes)
MAX_DEPTH = 64  # the C++ JSON reader's rule
SCHEMA_IDS = "https://ringtune.invalid/schemas/"
SCHEMAS = {
    "ringtune.pareto/1": "pareto.schema.json",
    "ringtune.compare/1": "compare.schema.json",
    "ringtune.evaluate/1": "evaluate.schema.json",
    "ringtune.simulate/1": "simulate.schema.json",
    "ringtune.sensitivity/1": "sensitivity.schema.json",
    "ringtune.verify/1": "verify.schema.json",
}


class ReportError(ValueError):
    """A report that is not what ringtune writes: the message names file, field and rule."""


def clip(text, n=80):
    text = str(text)
    return text if len(text) <= n else text[: n - 3] + "..."


def show(value):
    """A JSON value as a message quotes it (JSON text, clipped)."""
    try:
        return clip(json.dumps(value, allow_nan=True, ensure_ascii=False), 40)
    except (TypeError, ValueError, RecursionError):
        return clip(repr(value), 40)


def json_path(parts):
    out = ""
    for p in parts:
        if isinstance(p, int):
            out += "[%d]" % p
        else:
            out += ("." if out else "") + str(p)
    return out


def read_text(path):
    """The file's bytes, at most MAX_BYTES (read in chunks: stat alone misses /dev/zero)."""
    chunks, size = [], 0
    if os.path.isdir(path):
        raise ReportError("%s: is a directory, not a report" % path)
    with open(path, "rb") as f:
        st = os.fstat(f.fileno())
        if stat.S_ISDIR(st.st_mode):
            raise ReportError("%s: is a directory, not a report" % path)
        if stat.S_ISREG(st.st_mode) and st.st_size > MAX_BYTES:
            raise ReportError("%s: %d bytes, more than the limit of 64 MiB" % (path, st.st_size))
        while True:
            chunk = f.read(1 << 20)
            if not chunk:
                break
            size += len(chunk)
            if size > MAX_BYTES:
                raise ReportError("%s: larger than the limit of 64 MiB" % path)
            chunks.append(chunk)
    return b"".join(chunks)


def _object_pairs(origin):
    def hook(pairs):
        out = {}
        for k, v in pairs:
            if k in out:
                raise ReportError("%s: duplicate key %s (a key may appear only once in an object)"
                                  % (origin, show(k)))
            out[k] = v
        return out
    return hook


def _constant(origin):
    def hook(name):
        raise ReportError("%s: not valid JSON: %s (NaN and Infinity are not JSON numbers; every "
                          "number must be finite)" % (origin, name))
    return hook


def _check_depth(doc, origin):
    stack = [(doc, 1, [])]
    while stack:
        v, depth, path = stack.pop()
        if not isinstance(v, (dict, list)):
            continue
        if depth > MAX_DEPTH:
            where = clip(json_path(path), 60)
            raise ReportError("%s: %snested deeper than %d levels"
                              % (origin, where + ": " if where else "", MAX_DEPTH))
        items = v.items() if isinstance(v, dict) else enumerate(v)
        for k, c in items:
            stack.append((c, depth + 1, path + [k]))


def parse(text, origin):
    """JSON text (bytes or str) under the rules above; ReportError naming `origin`."""
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError as e:
            raise ReportError("%s: not valid UTF-8 at byte %d" % (origin, e.start)) from None
    if "\0" in text:
        raise ReportError("%s: contains a NUL byte at offset %d (JSON text has none)"
                          % (origin, text.index("\0")))
    try:
        doc = json.loads(text, object_pairs_hook=_object_pairs(origin),
                         parse_constant=_constant(origin))
    except RecursionError:
        raise ReportError("%s: nested deeper than %d levels" % (origin, MAX_DEPTH)) from None
    except ReportError:
        raise
    except ValueError as e:
        raise ReportError("%s: not valid JSON: %s" % (origin, e)) from None
    _check_depth(doc, origin)
    return doc


def _finite_floats(doc, origin):
    """A dict given directly (not read from text) may hold float('nan'): refused as JSON is."""
    stack = [(doc, [])]
    while stack:
        v, path = stack.pop()
        if isinstance(v, float) and (v != v or v in (float("inf"), float("-inf"))):
            raise ReportError("%s: %s: %s must be a finite number"
                              % (origin, clip(json_path(path), 60) or "(root)", v))
        if len(path) > MAX_DEPTH:
            raise ReportError("%s: %s: nested deeper than %d levels"
                              % (origin, clip(json_path(path), 60), MAX_DEPTH))
        if isinstance(v, dict):
            for k, c in v.items():
                if not isinstance(k, str):
                    raise ReportError("%s: %s: key %r must be a str"
                                      % (origin, clip(json_path(path), 60) or "(root)", k))
                stack.append((c, path + [k]))
        elif isinstance(v, (list, tuple)):
            stack.extend((c, path + [i]) for i, c in enumerate(v))


_TYPE_WORDS = {"boolean": "true or false", "integer": "an integer", "number": "a number",
               "string": "a string", "array": "an array", "object": "an object",
               "null": "null"}


def _rule(error):
    """The rule a jsonschema error broke, in the CLI's words where it has them."""
    v = error.validator
    if v == "type":
        types = error.validator_value
        types = types if isinstance(types, list) else [types]
        return "must be " + " or ".join(_TYPE_WORDS.get(t, t) for t in types)
    if v == "const":
        return "must be %s" % show(error.validator_value)
    if v == "enum":
        return "must be one of %s" % clip(", ".join(show(x) for x in error.validator_value), 200)
    if v in ("minimum", "exclusiveMinimum"):
        return "must be %s %s" % (">=" if v == "minimum" else ">", error.validator_value)
    if v in ("maximum", "exclusiveMaximum"):
        return "must be %s %s" % ("<=" if v == "maximum" else "<", error.validator_value)
    if v == "pattern":
        return "must match %s" % error.validator_value
    return clip(error.message, 160)


class Schemas:
    """The repository's report schemas, read from `directory`."""

    def __init__(self, directory):
        if jsonschema is None:
            raise ReportError("cannot validate reports: %s (install python3-jsonschema)"
                              % JSONSCHEMA_ERROR)
        self.directory = directory
        self.store = {}
        for name in sorted(os.listdir(directory)):
            if name.endswith(".schema.json"):
                with open(os.path.join(directory, name), "r", encoding="utf-8") as f:
                    s = json.load(f)
                self.store[s.get("$id", SCHEMA_IDS + name)] = s
        self._validators = {}

    def validator(self, file_name):
        if file_name not in self._validators:
            schema = self.store[SCHEMA_IDS + file_name]
            cls = jsonschema.validators.validator_for(schema)
            resolver = jsonschema.RefResolver(SCHEMA_IDS + file_name, schema, store=self.store)
            self._validators[file_name] = cls(schema, resolver=resolver)
        return self._validators[file_name]

    def check(self, doc, origin, kinds=None):
        """Validates a parsed report; returns its schema string. ReportError on the first
        broken rule (the deepest one jsonschema finds)."""
        _finite_floats(doc, origin)
        if not isinstance(doc, dict):
            raise ReportError("%s: %s must be an object (a ringtune report)" % (origin, show(doc)))
        kind = doc.get("schema")
        allowed = kinds or sorted(SCHEMAS)
        if kind not in allowed:
            raise ReportError("%s: schema: %s must be one of %s"
                              % (origin, show(kind), ", ".join(show(k) for k in allowed)))
        errors = list(self.validator(SCHEMAS[kind]).iter_errors(doc))
        if errors:
            e = min(errors, key=lambda e: (-len(e.absolute_path), str(list(e.absolute_path))))
            e = jsonschema.exceptions.best_match([e])
            path = list(e.absolute_path)
            if e.validator == "required":
                missing = [k for k in e.validator_value if k not in e.instance]
                where = clip(json_path(path), 60)
                raise ReportError("%s: %smissing %s (required by %s)"
                                  % (origin, where + ": " if where else "",
                                     show(missing[0]) if missing else "a key", SCHEMAS[kind]))
            if e.validator == "additionalProperties" and isinstance(e.instance, dict):
                known = set((e.schema.get("properties") or {}).keys())
                extra = [k for k in e.instance if k not in known]
                where = clip(json_path(path), 60)
                raise ReportError("%s: %sunknown key %s (not in %s)"
                                  % (origin, where + ": " if where else "",
                                     show(extra[0]) if extra else "", SCHEMAS[kind]))
            raise ReportError("%s: %s: %s %s (%s)" % (origin, clip(json_path(path), 60) or "(root)",
                                                     show(e.instance), _rule(e), SCHEMAS[kind]))
        if kind == "ringtune.pareto/1":
            _check_front(doc, doc["objectives"], origin, "")
        elif kind == "ringtune.compare/1":
            for i, fam in enumerate(doc.get("families") or []):
                if isinstance(fam, dict):
                    _check_front(fam, doc["objectives"], origin, "families[%d]." % i)
        return kind


INT64_MAX = (1 << 63) - 1


def _check_front(section, names, origin, where):
    """What the schema cannot state about a front: every point, and the baseline, has every
    objective of `names` (in objectives and in normalized), its id and settled fit in 64 bits,
    and the knee's index is a row of the front."""
    points = section.get("pareto") or []
    baseline = section.get("baseline")
    if isinstance(baseline, dict) and isinstance(baseline.get("objectives"), dict):
        for n in names:
            if n not in baseline["objectives"]:
                raise ReportError("%s: %sbaseline.objectives: missing %s (the baseline has "
                                  "every objective of \"objectives\")" % (origin, where, show(n)))
    for i, p in enumerate(points):
        for key in ("objectives", "normalized"):
            values = p.get(key)
            if not isinstance(values, dict):
                continue
            for n in names:
                if n not in values:
                    raise ReportError("%s: %spareto[%d].%s: missing %s (every point has every "
                                      "objective of \"objectives\")"
                                      % (origin, where, i, key, show(n)))
        for key in ("id", "settled"):
            v = p.get(key)
            if isinstance(v, int) and not 0 <= v <= INT64_MAX:
                raise ReportError("%s: %spareto[%d].%s: %d must be in [0, %d]"
                                  % (origin, where, i, key, v, INT64_MAX))
    knee = section.get("knee")
    if isinstance(knee, dict) and isinstance(knee.get("index"), int):
        if not 0 <= knee["index"] < len(points):
            raise ReportError("%s: %sknee.index: %d must be in [0, %d] (a row of pareto)"
                              % (origin, where, knee["index"], len(points) - 1))


def find_schemas(*candidates):
    """The first of `candidates` that is a directory holding pareto.schema.json."""
    for c in candidates:
        if c and os.path.isfile(os.path.join(c, "pareto.schema.json")):
            return c
    raise ReportError("cannot find ringtune's JSON schemas (looked in: %s); set "
                      "RINGTUNE_SCHEMA_DIR to the schemas/ directory"
                      % ", ".join(c for c in candidates if c))
