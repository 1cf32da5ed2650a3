#!/usr/bin/env python3
"""Checks the README and the manual in docs/: every relative link resolves to a file of the
repository and, with a #fragment, to a heading of that file (GitHub's anchor rules); the README
stays at most 300 lines; no page names a tracker letter ("issue G") or tells its history
("before the SIMD build", "for the record").

Usage: check_docs.py SOURCE_DIR. Exits 1 with one line per problem."""
import os
import re
import sys

LINK = re.compile(r"(?<!\!)\[[^\]]*\]\(([^)\s]+)\)|!\[[^\]]*\]\(([^)\s]+)\)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
TRACKER = re.compile(r"\bissues? [A-Z]\b|\b[A-Z]['’]s (fix|change|work)\b")
# Phrases that tell a page's history instead of what is.
HISTORY = re.compile(r"\b(before|after) the [^.,;:]{0,40}?\b(build|turn|change|fix|rewrite)s?\b"
                     r"|\bfor the record\b|\bnot re-measured\b|\ba turn (earlier|ago)\b"
                     r"|\bof the earlier (figures|tables|runs)\b", re.IGNORECASE)
README_MAX_LINES = 300


def slug(text):
    text = re.sub(r"`([^`]*)`", r"\1", text)
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    text = text.strip().lower()
    text = "".join(c for c in text if c.isalnum() or c in " -_")
    return text.replace(" ", "-")


def anchors(path):
    seen = {}
    out = set()
    fence = False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("```"):
                fence = not fence
                continue
            m = None if fence else HEADING.match(line)
            if not m:
                continue
            s = slug(m.group(2))
            n = seen.get(s, 0)
            seen[s] = n + 1
            out.add(s if n == 0 else f"{s}-{n}")
    return out


def main():
    root = os.path.abspath(sys.argv[1])
    pages = [os.path.join(root, "README.md")]
    docs = os.path.join(root, "docs")
    pages += sorted(os.path.join(docs, p) for p in os.listdir(docs) if p.endswith(".md"))
    problems = []
    cache = {}
    for page in pages:
        rel = os.path.relpath(page, root)
        with open(page, encoding="utf-8") as f:
            lines = f.read().split("\n")
        if rel == "README.md" and len(lines) - 1 > README_MAX_LINES:
            problems.append(f"README.md: {len(lines) - 1} lines, more than {README_MAX_LINES}")
        fence = False
        for no, line in enumerate(lines, 1):
            if line.startswith("```"):
                fence = not fence
                continue
            if fence:
                continue
            if TRACKER.search(line):
                problems.append(f"{rel}:{no}: names a tracker letter: {line.strip()}")
            if HISTORY.search(line):
                problems.append(f"{rel}:{no}: tells history: {line.strip()}")
            for m in LINK.finditer(line):
                target = m.group(1) or m.group(2)
                if re.match(r"[a-z]+:", target):
                    continue
                path, _, frag = target.partition("#")
                dest = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
                if not os.path.commonpath([root, dest]) == root:
                    problems.append(f"{rel}:{no}: {target} leaves the repository")
                    continue
                if not os.path.exists(dest):
                    problems.append(f"{rel}:{no}: {target}: no such file")
                    continue
                if frag:
                    if not dest.endswith(".md"):
                        problems.append(f"{rel}:{no}: {target}: a fragment on a non-markdown file")
                        continue
                    if dest not in cache:
                        cache[dest] = anchors(dest)
                    if frag not in cache[dest]:
                        problems.append(f"{rel}:{no}: {target}: no heading #{frag} in "
                                        f"{os.path.relpath(dest, root)}")
    for p in problems:
        print(p)
    if problems:
        return 1
    print(f"{len(pages)} pages, every relative link resolves")
    return 0


if __name__ == "__main__":
    sys.exit(main())
