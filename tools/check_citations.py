#!/usr/bin/env python3
"""Checks that every `docs/X.md §N` citation in the tree names a doc that exists and a numbered heading in it.

Also checks bare `§N` references inside the docs that number their own sections (a bare § there means "this
page"; thesis sections are written "thesis §N"). Prints each broken citation as file:line and exits 1 if any.
Usage: tools/check_citations.py [REPO_ROOT]
"""
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
# One § reference, then more joined by ", " "-" "/" " and " (a chain shares its owner).
REF = r"§\d+(?:\.\d+)*"
CHAIN = re.compile(r"(?P<owner>`?docs/(?P<doc>[a-z_]+)\.md`?\s+|(?P<thesis>[Tt]hesis\s+)|)"
                   r"(?P<refs>" + REF + r"(?:(?:, | and |-|/)" + REF + r")*)")
HEADING = re.compile(r"^#+\s+(\d+(?:\.\d+)*)\.?\s")


def sections(doc: pathlib.Path) -> set[str]:
    return {m.group(1) for line in doc.read_text().splitlines() if (m := HEADING.match(line))}


def tracked_files() -> list[pathlib.Path]:
    out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    return [ROOT / p for p in out.splitlines() if (ROOT / p).is_file()]


def main() -> int:
    docs = {p.stem: sections(p) for p in (ROOT / "docs").glob("*.md")}
    self_numbered = {name for name, secs in docs.items() if secs}
    problems = []
    checked = 0
    for path in tracked_files():
        try:
            text = path.read_text()
        except UnicodeDecodeError:
            continue
        rel = path.relative_to(ROOT)
        own = path.stem if rel.parent == pathlib.Path("docs") and path.stem in self_numbered else None
        for n, line in enumerate(text.splitlines(), 1):
            for m in re.finditer(r"`?docs/([a-z_]+)\.md", line):
                if m.group(1) not in docs:
                    problems.append(f"{rel}:{n}: docs/{m.group(1)}.md does not exist")
            for m in CHAIN.finditer(line):
                if m.group("thesis"):
                    continue
                doc = m.group("doc") or own
                if doc is None or doc not in docs:
                    continue
                for ref in re.findall(REF, m.group("refs")):
                    checked += 1
                    if ref[1:] not in docs[doc]:
                        problems.append(f"{rel}:{n}: docs/{doc}.md has no section {ref}")
    for p in problems:
        print(p)
    print(f"{checked} section references checked, {len(problems)} problems", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
