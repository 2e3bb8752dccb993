"""The documentation holds together (suite 'docs').

- Every citation of a Markdown file's numbered section in the source
  (src, include, tests, scripts; e.g. a comment citing a section of
  doc/model.md), and in README.md and doc/*.md themselves, names a file that
  exists and a section number that is one of its headings ("## 6. ...",
  "### 1.2 ..."). A citation of a named README section ("the README's
  benchmark section") needs a README heading with that word.
- Every relative link in README.md and doc/*.md points to a file that
  exists, and its #anchor, if any, to a heading of that file (GitHub's
  anchors).
- Every table row in README.md and doc/*.md has as many cells as its
  header (GitHub splits a cell at a | even inside code).
- README.md has at most 250 lines.

The checker first runs on a small tree with known defects and must find
each of them (and nothing in the good parts), so that it cannot pass by
finding nothing."""
import os
import re
import shutil
import sys
import tempfile

SRC = os.environ.get("SS_SOURCE_ROOT", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SELF = os.path.abspath(__file__)
README_MAX_LINES = 250
SOURCE_DIRS = ("src", "include", "tests", "scripts")
SOURCE_EXT = (".c", ".h", ".in", ".py", ".build", ".sh", ".ss", ".txt")
# Files another part of the build generates; a link to one that is missing
# is reported but not counted as a failure (the command reference, written
# from the command table by its own generator and test).
GENERATED = set()  # doc/commands.md is checked in (tests/cli: cli_reference)

# "FILE.md section 3", "FILE.md sections 1, 3", "FILE.md, section 1.2",
# "FILE.md's section 4", "FILE.md sections 2 and 5"
NUM = r"\d+(?:\.\d+)*"
# white space, across comment lines too ("\n * ", "\n# ", "\n// ")
SP = r"(?:[ \t]|\n[ \t]*(?:\*(?!/)|//+|#+)?)+"
CITE = re.compile(rf"([A-Za-z0-9_./-]*[A-Za-z0-9_-]\.md)(?:'s)?,?{SP}sections?{SP}"
                  rf"({NUM}(?:(?:{SP})?(?:,|and|&)(?:{SP})?{NUM})*)")
README_NAMED = re.compile(rf"\bREADME(?:\.md)?(?:'s|,)?{SP}([A-Za-z][A-Za-z-]*){SP}section\b")
LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)\)|!\[[^\]]*\]\(([^)\s]+)\)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
SECNUM = re.compile(rf"^({NUM})\.?(?:\s|$)")


def headings(path):
    """The headings of a Markdown file, outside fenced code blocks."""
    out, fence = [], False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.lstrip().startswith("```"):
                fence = not fence
                continue
            m = None if fence else HEADING.match(line.rstrip("\n"))
            if m:
                out.append(m.group(2))
    return out


def section_numbers(path):
    return {m.group(1) for h in headings(path) for m in [SECNUM.match(h)] if m}


def slug(text):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces
    to hyphens."""
    text = re.sub(r"`|\*\*|__", "", text.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path):
    seen, out = {}, set()
    for h in headings(path):
        s = slug(h)
        n = seen.get(s, 0)
        seen[s] = n + 1
        out.add(s if n == 0 else f"{s}-{n}")
    return out


def line_of(text, pos):
    return text.count("\n", 0, pos) + 1


def source_files(root):
    for d in SOURCE_DIRS:
        for dirpath, dirnames, filenames in os.walk(os.path.join(root, d)):
            dirnames[:] = [x for x in dirnames if not x.startswith(".")]
            for name in sorted(filenames):
                path = os.path.join(dirpath, name)
                if os.path.samefile(path, SELF):
                    continue  # its own examples of citations are fixtures
                if name.endswith(SOURCE_EXT) or (d == "scripts" and "." not in name):
                    yield path


def doc_files(root):
    out = [os.path.join(root, "README.md")]
    ddir = os.path.join(root, "doc")
    if os.path.isdir(ddir):
        out += [os.path.join(ddir, n) for n in sorted(os.listdir(ddir)) if n.endswith(".md")]
    return [p for p in out if os.path.exists(p)]


def resolve(root, citing, target):
    """A cited file: relative to the citing file's folder, else to the root."""
    for base in (os.path.dirname(citing), root):
        p = os.path.normpath(os.path.join(base, target))
        if os.path.isfile(p):
            return p
    return None


def check_citations(root, path, text, problems):
    rel = os.path.relpath(path, root)
    for m in CITE.finditer(text):
        target, nums = m.group(1), re.findall(NUM, m.group(2))
        line = line_of(text, m.start())
        p = resolve(root, path, target)
        if not p:
            problems.append(f"{rel}:{line}: cites {target} section {', '.join(nums)}: "
                            f"no such file in the repository")
            continue
        have = section_numbers(p)
        for n in nums:
            if n not in have:
                problems.append(f"{rel}:{line}: cites {target} section {n}, which "
                                f"{os.path.relpath(p, root)} does not have (it has "
                                f"{', '.join(sorted(have, key=lambda s: [int(x) for x in s.split('.')])) or 'no numbered sections'})")
    readme = os.path.join(root, "README.md")
    for m in README_NAMED.finditer(text):
        word = m.group(1).lower()
        hs = headings(readme) if os.path.exists(readme) else []
        if not any(word in h.lower() for h in hs):
            problems.append(f"{rel}:{line_of(text, m.start())}: cites the README's {m.group(1)} section, which README.md "
                            f"does not have")


def check_links(root, path, text, problems):
    rel = os.path.relpath(path, root)
    fence = False
    for n, line in enumerate(text.splitlines(), 1):
        if line.lstrip().startswith("```"):
            fence = not fence
        if fence or line.startswith("    "):
            continue
        for m in LINK.finditer(re.sub(r"`[^`]*`", "", line)):
            target = m.group(1) or m.group(2)
            if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
                continue
            file, _, anchor = target.partition("#")
            dest = os.path.normpath(os.path.join(os.path.dirname(path), file)) if file else path
            if not os.path.exists(dest):
                if os.path.relpath(dest, root) in GENERATED:
                    print(f"note: {rel}:{n}: links to {file}, generated elsewhere and not "
                          f"in this tree yet", flush=True)
                    continue
                problems.append(f"{rel}:{n}: links to {file}, which does not exist")
                continue
            if anchor and dest.endswith(".md") and anchor not in anchors(dest):
                problems.append(f"{rel}:{n}: links to {target}: {os.path.relpath(dest, root)} "
                                f"has no heading with the anchor #{anchor}")


TABLE_RULE = re.compile(r"^\|(?:\s*:?-+:?\s*\|)+\s*$")
PIPE = re.compile(r"(?<!\\)\|")  # GitHub splits cells at every unescaped |, in code too


def check_tables(root, path, text, problems):
    """Every row of a table has as many cells as its header."""
    rel = os.path.relpath(path, root)
    lines = text.splitlines()
    i = 0
    while i + 1 < len(lines):
        if lines[i].startswith("|") and TABLE_RULE.match(lines[i + 1]):
            cells = len(PIPE.findall(lines[i]))
            j = i + 2
            while j < len(lines) and lines[j].startswith("|"):
                got = len(PIPE.findall(lines[j]))
                if got != cells:
                    problems.append(f"{rel}:{j + 1}: a table row of {got - 1} cells under a "
                                    f"header of {cells - 1} (an unescaped | in a cell?)")
                j += 1
            i = j
        else:
            i += 1


def check_tree(root):
    problems = []
    for path in list(source_files(root)):
        try:
            text = open(path, encoding="utf-8").read()
        except (UnicodeDecodeError, OSError):
            continue
        check_citations(root, path, text, problems)
    for path in doc_files(root):
        text = open(path, encoding="utf-8").read()
        check_citations(root, path, text, problems)
        check_links(root, path, text, problems)
        check_tables(root, path, text, problems)
    readme = os.path.join(root, "README.md")
    if os.path.exists(readme):
        n = len(open(readme, encoding="utf-8").read().splitlines())
        if n > README_MAX_LINES:
            problems.append(f"README.md: {n} lines, more than {README_MAX_LINES} (the manual is doc/)")
    else:
        problems.append("README.md: missing")
    return problems


def self_test():
    """The checker on a tree with known defects."""
    root = tempfile.mkdtemp(prefix="stickslip-docs-")
    try:
        def put(rel, text):
            p = os.path.join(root, rel)
            os.makedirs(os.path.dirname(p), exist_ok=True)
            with open(p, "w", encoding="utf-8") as f:
                f.write(text)
        put("doc/m.md", "# M\n\n## 1. One\n\n### 1.2 Sub\n\n## 3. Three: the end\n\n"
                        "```\n## 9. in a code block\n```\n\n"
                        "| a | b |\n| --- | --- |\n| `x \\| y` | 1 |\n| `x | y` | 2 |\n")
        put("README.md", "x\n" * (README_MAX_LINES + 1) +
            "[ok](doc/m.md#3-three-the-end) [bad anchor](doc/m.md#2-two) [gone](doc/gone.md)\n"
            "[web](https://example.org/x.md) `[code](doc/nothere.md)`\n")
        put("src/a.c", "/* good: doc/m.md sections 1, 3 and doc/m.md\n * section 1.2 */\n"
                       "/* bad: doc/m.md section 2, broken over\n * lines: doc/m.md sections 3, 9 */\n"
                       "/* MISSING.md section 1; see the README's benchmark section */\n")
        got = check_tree(root)
        want = [("src/a.c", "doc/m.md section 2,"), ("src/a.c", "doc/m.md section 9,"),
                ("src/a.c", "MISSING.md section 1: no such file"),
                ("src/a.c", "README's benchmark section"),
                ("README.md", "#2-two"), ("README.md", "doc/gone.md, which does not exist"),
                ("README.md:", f"{README_MAX_LINES + 3} lines"),
                ("doc/m.md:16:", "a table row of 3 cells under a header of 2")]
        bad = []
        for f, what in want:
            if not any(p.startswith(f) and what in p for p in got):
                bad.append(f"the checker missed: {f} ... {what}")
        if len(got) != len(want):
            bad.append(f"the checker found {len(got)} problems, expected {len(want)}:\n  " +
                       "\n  ".join(got))
        return bad
    finally:
        shutil.rmtree(root, True)


def main():
    failures = self_test()
    sys.stdout.flush()
    for f in failures:
        print("FAIL (self-test):", f, file=sys.stderr)
    problems = check_tree(os.path.abspath(SRC))
    for p in problems:
        print("FAIL:", p, file=sys.stderr)
    n = len(failures) + len(problems)
    print(f"docs: {n} problems" + ("" if n else " (citations, links, tables and the README's length checked)"))
    sys.exit(1 if n else 0)


if __name__ == "__main__":
    main()
