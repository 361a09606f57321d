#!/usr/bin/env python3
"""Points the code's references to the contract at the project's own docs (issue 25, item 7).

Rewrites, in src/, tests/ and README.md (run from anywhere; idempotent, so it can be run again
after a merge brings new references):
  - "SPEC §N" (also "SPEC §N's", "SPEC §3/§5") to the docs/ page that holds that part of the
    contract, as a Markdown link in README.md;
  - "eq. 3.N" (the seed's equation numbers) to "docs/method.md eq. 3.N", where docs/method.md
    carries the equations under the same numbers;
  - "`suspension-model-chapter3` (the seed)" to "the seed (docs/method.md)";
  - in tests/it, the one assertion on a report page's text, to the page's HTML-escaped "/".
A "SPEC §N" with no page here (§8 the car, §10 packaging) stops the script, naming it.
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
PAGES = {
    "1": "docs/conventions.md",
    "2": "docs/design-file.md",
    "3": "docs/columns.md",
    "4": "docs/commands.md",
    "5": "docs/actuation.md",
    "6": "docs/roll.md",
    "7": "docs/sensitivity.md",
    "9": "docs/loads.md",
}
SPEC = re.compile(r"SPEC §(\d+)(?:/§\d+)?")
# "eq. 3.5" not already behind "docs/method.md ".
EQ = re.compile(r"(?<!docs/method\.md )\beq\. (3\.\d+)")


def page(m, markdown):
    n = m.group(1)
    if n not in PAGES:
        sys.exit(f"tools/respec.py: no docs/ page for SPEC §{n} ({m.group(0)!r}); add one to PAGES")
    p = PAGES[n]
    return f"[{p}]({p})" if markdown else p


def files():
    for top in ["src", "tests"]:
        for p in sorted((ROOT / top).rglob("*")):
            if p.is_file() and p.suffix in {".rs", ".md", ".html", ".j2", ".txt", ".sh", ".yaml"}:
                yield p
    yield ROOT / "README.md"


changed = 0
for path in files():
    text = path.read_text(encoding="utf-8")
    markdown = path.suffix == ".md"
    new = SPEC.sub(lambda m: page(m, markdown), text)
    new = EQ.sub(r"docs/method.md eq. \1", new)
    new = new.replace("`suspension-model-chapter3` (the seed)", "the seed (docs/method.md)")
    # A test that reads the report's HTML sees the page's "/" escaped (minijinja writes &#x2f;).
    if path.parent.name == "it":
        new = new.replace('section (docs/actuation.md)")', 'section (docs&#x2f;actuation.md)")')
    if new != text:
        path.write_text(new, encoding="utf-8")
        changed += 1
        print(path.relative_to(ROOT))
print(f"tools/respec.py: {changed} files rewritten", file=sys.stderr)
