#!/usr/bin/python3
"""Rewrite docs/plc.md's generated sections from the dictionary.

    /usr/bin/python3 scripts/update_plc_docs.py BUILD/apps/servopneu/servopneu [docs/plc.md]

Each section `servopneu objects ID --markdown` prints, markers included, replaces the
text between the same markers in the file; everything outside the markers is kept. A
section whose markers are missing or repeated is refused (a merge can leave a marker
twice), and the file is written only when every section was found.
"""
import os
import re
import subprocess
import sys
import tempfile

BEGIN = re.compile(r"^<!-- objects:(\w+) begin: .*-->\n", re.M)


def section_ids(binary):
    text = subprocess.run([binary, "objects", "--markdown"], check=True,
                          capture_output=True, text=True).stdout
    return BEGIN.findall(text)


def replace_section(docs, binary, section_id, path):
    new = subprocess.run([binary, "objects", section_id, "--markdown"], check=True,
                         capture_output=True, text=True).stdout
    begin = new.splitlines()[0]
    end = f"<!-- objects:{section_id} end -->"
    for marker in (begin, end):
        count = docs.count(marker + "\n")
        if count != 1:
            sys.exit(f"{path}: the marker '{marker}' appears {count} times, allowed once")
    start = docs.index(begin + "\n")
    stop = docs.index(end + "\n", start) + len(end) + 1
    return docs[:start] + new + docs[stop:]


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    binary = sys.argv[1]
    path = sys.argv[2] if len(sys.argv) == 3 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "docs", "plc.md")
    with open(path) as f:
        docs = f.read()
    updated = docs
    for section_id in section_ids(binary):
        updated = replace_section(updated, binary, section_id, path)
    if updated == docs:
        print(f"{path}: already up to date")
        return
    # Written beside the file and renamed over it: an interrupted run leaves the old file.
    with tempfile.NamedTemporaryFile("w", dir=os.path.dirname(path), delete=False) as f:
        f.write(updated)
    os.replace(f.name, path)
    print(f"{path}: generated sections rewritten")


if __name__ == "__main__":
    main()
