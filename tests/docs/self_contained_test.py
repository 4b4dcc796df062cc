#!/usr/bin/python3
"""The project's documents stand on their own.

Fails when a tracked file (docs, comments, scenarios, scripts) refers outside the
repository: to design notes that only existed beside it, to a shared folder, or to an
absolute path of the machine it was written on. Also fails when a reference of the form
docs/NAME.md "Heading" (or docs/NAME.md, "Heading") names a doc that does not exist or a
heading that the doc does not have, and when a page of docs/ (or the README) names a
file of the repository that does not exist (a file that moved), so that a pointer into
the docs, or from them, cannot go stale.

usage: self_contained_test.py SOURCE_DIR
"""
import os
import re
import subprocess
import sys

# Assembled from pieces so that this file does not match itself.
FORBIDDEN = [
    ("a design note's file name", re.compile(
        r"\b(" + "|".join(["plant" + "-reference", "plc" + "-interface", "control" + "-laws",
                           "reference" + "-data", "thesis" + "-summary"]) + r")\b")),
    ("a folder beside the repository", re.compile(r"(\.\./|/work/)" + "shared" + r"\b")),
    ("a shared design folder", re.compile(r"\b" + "shared" + r"/(design|seed)\b")),
    ("a design note", re.compile(r"\bdesign " + r"notes?\b", re.IGNORECASE)),
    ("an absolute path of the development machine", re.compile(r"(?<![\w.])/work/(main|shared)\b")),
]
DOC_REFERENCE = re.compile(r'\bdocs/([A-Za-z0-9_-]+\.md),? "([^"\n]{2,80})"')
# A repository path as the docs write it: a top-level folder, then a file with an extension.
REPO_PATH = re.compile(r"(?<![\w./-])((?:firmware|plant|sim|io|apps|tests|targets|scripts|bench|"
                       r"scenarios|docs|web/src)/[\w./-]*\w\.(?:hpp|cpp|h|py|sh|toml|md|js|json))\b")
SKIP_DIRS = {".git", "node_modules", "out", "__pycache__"}
SELF = os.path.join("tests", "docs", "self_contained_test.py")


def tracked_files(root):
    if os.path.isdir(os.path.join(root, ".git")):
        out = subprocess.run(["git", "-C", root, "ls-files", "-z"], capture_output=True,
                             check=True).stdout.decode()
        return [f for f in out.split("\0") if f and not f.startswith("build")]
    files = []
    for dirpath, dirnames, filenames in os.walk(root):
        rel = os.path.relpath(dirpath, root)
        dirnames[:] = [d for d in dirnames
                       if d not in SKIP_DIRS and not (rel == "." and d.startswith("build"))]
        files += [os.path.normpath(os.path.join(rel, f)) for f in filenames]
    return files


def read_text(path):
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError:
        return None
    if b"\0" in data[:8192]:
        return None  # binary
    return data.decode("utf-8", errors="replace")


def headings(text):
    return [re.sub(r"[`*]", "", line.lstrip("#").strip()).lower()
            for line in text.splitlines() if re.match(r"#{1,6} ", line)]


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    root = sys.argv[1]
    problems = []
    doc_headings = {}
    files = tracked_files(root)
    for rel in files:
        if rel == SELF:
            continue
        text = read_text(os.path.join(root, rel))
        if text is None:
            continue
        for number, line in enumerate(text.splitlines(), 1):
            for what, pattern in FORBIDDEN:
                m = pattern.search(line)
                if m:
                    problems.append(f"{rel}:{number}: refers to {what} ('{m.group(0)}'): "
                                    f"cite docs/*.md or the literature instead")
            for m in DOC_REFERENCE.finditer(line):
                doc, heading = m.group(1), m.group(2)
                path = os.path.join(root, "docs", doc)
                if doc not in doc_headings:
                    doc_text = read_text(path)
                    doc_headings[doc] = None if doc_text is None else headings(doc_text)
                if doc_headings[doc] is None:
                    problems.append(f"{rel}:{number}: docs/{doc} does not exist")
                elif not any(heading.lower() in h for h in doc_headings[doc]):
                    problems.append(f"{rel}:{number}: docs/{doc} has no heading "
                                    f"\"{heading}\"")
    pages = [f for f in files if (f.startswith("docs/") and f.endswith(".md")) or f == "README.md"]
    for rel in pages:
        text = read_text(os.path.join(root, rel)) or ""
        for number, line in enumerate(text.splitlines(), 1):
            for m in REPO_PATH.finditer(line):
                if not os.path.exists(os.path.join(root, m.group(1))):
                    problems.append(f"{rel}:{number}: names {m.group(1)}, which does not exist")
    for p in problems:
        print(p)
    print(f"{len(files)} files checked, {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
