#!/usr/bin/env python3
"""Writes the robustness report (docs/robustness.md) from the tests' own records.

Each test that tries a bad input appends one JSON line per case to
build/robustness/<pid>.jsonl (tests/support/robustness_record.h), after the
case's checks: {"area", "class", "case", "outcome"}. scripts/fuzz.sh adds a
line per libFuzzer target that ran clean to build/robustness/fuzz.jsonl
(area "fuzzing"). This script gathers them into one Markdown page: every
bad-input class, how many cases, and what the tool or library did.

Usage: scripts/robustness_report.py [--records DIR] [--out FILE]
  --records DIR  the records (default: build/robustness of the repository)
  --out FILE     the page to write (default: build/robustness.md)
Exit status: 0 written; 1 no records (run bash scripts/test.sh first).
Standard library only.
"""

import argparse
import collections
import datetime
import glob
import json
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The areas in the order of the page, each with what it covers; any other
# area comes after them (by name), and fuzzing last.
AREAS = [
    ("readers", "The mesh file readers: OBJ, PLY, OFF, STL, glTF, GLB, Draco."),
    ("decoder", "Decoding .scm files: ScmDecoder, read_scm, scm-info, scm-extract-lod."),
    ("geometry", "Degenerate or hard geometry reaching validation and the remesher."),
    ("limits", "Size, time and memory limits."),
    ("outputs", "No lost data: an output onto an input, signals, failed and concurrent writes."),
    ("concurrency", "Threads."),
]
FUZZING = ("fuzzing", "The libFuzzer targets of tests/fuzz/, with ASan and UBSan, run by scripts/fuzz.sh.")
FIELDS = ("area", "class", "case", "outcome")
MAX_OUTCOMES = 4  # per class; the rest are counted
MAX_CASE_LIST = 600  # characters: a class's case names are listed only when this short


def read_records(directory):
    """The distinct records of every *.jsonl in `directory`, and how many lines were malformed."""
    records, malformed = set(), 0
    for path in sorted(glob.glob(os.path.join(directory, "*.jsonl"))):
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                if not line.strip():
                    continue
                try:
                    r = json.loads(line)
                    records.add(tuple(str(r[k]) for k in FIELDS))
                except (ValueError, KeyError, TypeError):
                    malformed += 1  # e.g. a line cut short by a crash
    return records, malformed


def natural(text):
    """A sort key that puts "line 2" before "line 10", whatever the case of the letters."""
    return [int(part) if part.isdigit() else part.lower() for part in re.split(r"(\d+)", text)]


def area_order(areas):
    known = [a for a, _ in AREAS]
    others = sorted(a for a in areas if a not in known and a != FUZZING[0])
    return [a for a in known if a in areas] + others + ([FUZZING[0]] if FUZZING[0] in areas else [])


def cell(text):
    """`text` safe in a Markdown table cell (and in inline HTML)."""
    text = " ".join(str(text).split())
    text = text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    for c in "\\`*|":
        text = text.replace(c, "\\" + c)
    # An underscore inside a word (max_base_triangles) is no emphasis: left as it is.
    return re.sub(r"(?<![0-9A-Za-z])_|_(?![0-9A-Za-z])", r"\\_", text)


def plural(n, word):
    return f"{n} {word}" if n == 1 else f"{n} {word}{'es' if word.endswith('s') else 's'}"


def anchor(heading):
    """The id GitHub gives a heading."""
    return "".join(c for c in heading.lower().replace(" ", "-") if c.isalnum() or c in "-_")


def outcomes_cell(records):
    """The distinct outcomes of a class's records, most frequent first: with
    their counts, or, an outcome of one case, with the case's name."""
    cases = collections.defaultdict(list)
    for _, _, case, outcome in records:
        cases[outcome].append(case)
    shown = [(-len(c), f"{cell(o)} ({len(c)} cases)" if len(c) > 1 else f"{cell(c[0])}: {cell(o)}")
             for o, c in cases.items()]
    shown = [text for _, text in sorted(shown, key=lambda item: (item[0], natural(item[1])))]
    if len(shown) > MAX_OUTCOMES:
        shown = shown[:MAX_OUTCOMES] + [f"... and {len(shown) - MAX_OUTCOMES} more"]
    return "<br>".join(shown)


def report(records, malformed, date):
    by_area = collections.defaultdict(lambda: collections.defaultdict(list))
    for r in records:
        by_area[r[0]][r[1]].append(r)
    descriptions = dict(AREAS + [FUZZING])
    areas = area_order(by_area)

    def cases(class_records):
        return len({r[2] for r in class_records})

    total_classes = sum(len(by_area[a]) for a in areas)
    total_cases = sum(cases(rs) for a in areas for rs in by_area[a].values())
    lines = [
        "# Robustness",
        "",
        "Every class of bad input the test suite tries, how many cases of each, and what the tool or library does "
        "with them. This page is generated by `scripts/robustness_report.py` from the records the tests write "
        "after each case's checks (`tests/support/robustness_record.h`) when the suite runs (`bash scripts/test.sh`), "
        f"so it says what the tests asserted: {plural(len(records), 'record')}, {date}. Do not edit it by hand.",
        "",
        "| area | bad-input classes | cases |",
        "| --- | ---: | ---: |",
    ]
    for a in areas:
        area_cases = sum(cases(rs) for rs in by_area[a].values())
        lines.append(f"| [{cell(a)}](#{anchor(a)}) | {len(by_area[a])} | {area_cases} |")
    lines.append(f"| **all** | **{total_classes}** | **{total_cases}** |")
    if FUZZING[0] not in by_area:
        lines += ["", "No fuzzing records: `scripts/fuzz.sh` did not run, or was skipped (no clang or libFuzzer)."]
    if malformed:
        lines += ["", f"({plural(malformed, 'malformed record line')} left out.)"]

    for a in areas:
        lines += ["", f"## {a}", ""]
        if a in descriptions:
            lines += [descriptions[a], ""]
        lines += ["| class | cases | what the tool or library does |", "| --- | ---: | --- |"]
        for name in sorted(by_area[a], key=natural):
            rs = by_area[a][name]
            lines.append(f"| {cell(name)} | {cases(rs)} | {outcomes_cell(rs)} |")
        listed = []
        for name in sorted(by_area[a], key=natural):
            names = sorted({r[2] for r in by_area[a][name]}, key=natural)
            text = "; ".join(cell(n) for n in names)
            if len(text) <= MAX_CASE_LIST:
                listed.append(f"- {cell(name)}: {text}")
        if listed:
            lines += ["", "<details><summary>The cases</summary>", ""] + listed + ["", "</details>"]
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--records", default=os.path.join(ROOT, "build", "robustness"),
                        help="the directory of *.jsonl records (default: build/robustness)")
    parser.add_argument("--out", default=os.path.join(ROOT, "build", "robustness.md"),
                        help="the Markdown file to write (default: build/robustness.md)")
    args = parser.parse_args()

    if not os.path.isdir(args.records):
        sys.exit(f"robustness_report: there is no directory {args.records}: run the test suite first "
                 "(bash scripts/test.sh), whose tests write the records there")
    records, malformed = read_records(args.records)
    if not records:
        sys.exit(f"robustness_report: no records in {args.records} (no lines in *.jsonl files): run the test suite "
                 "first (bash scripts/test.sh), whose tests write them")
    # SOURCE_DATE_EPOCH, when set, makes the page the same bytes from the same records.
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    when = datetime.datetime.fromtimestamp(int(epoch), datetime.timezone.utc) if epoch else datetime.datetime.now()
    text = report(records, malformed, when.date().isoformat())
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w", encoding="utf-8") as f:
        f.write(text)
    areas = {r[0] for r in records}
    classes = {(r[0], r[1]) for r in records}
    cases = {(r[0], r[1], r[2]) for r in records}
    print(f"robustness_report: wrote {args.out}: {plural(len(records), 'record')}, {plural(len(areas), 'area')}, "
          f"{plural(len(classes), 'class')}, {plural(len(cases), 'case')}"
          + (f" ({plural(malformed, 'malformed line')} left out)" if malformed else ""))


if __name__ == "__main__":
    main()
