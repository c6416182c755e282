"""Checks that the documentation's links resolve.

Usage: check_links.py SOURCE_DIR [FILE.md ...]

For README.md, CHANGELOG.md, docs/*.md and the other tracked *.md files (or the
files given): every relative link and image ([text](path), [text](path#anchor),
[text](#anchor), reference definitions) names a file or folder that exists, and
every #anchor matches a heading of the target file by GitHub's slug rules (or an
explicit <a id="..."> / <a name="...">). Links inside code spans and fenced
code blocks are not links. External links (http:, https:, mailto:) are not
fetched.

Also, in the source tree (C++, proto, Python, CMake, shell, YAML): every
"docs/<name>.md#<anchor>" written in a comment names an existing file and heading,
so code that cites the design keeps pointing somewhere.

Prints one line per broken link and exits 1 if there is any."""
import os
import re
import sys
import unicodedata

SKIP_DIRS = {".git", "build", "node_modules"}
SOURCE_EXTENSIONS = (".h", ".cc", ".proto", ".py", ".cmake", ".sh", ".txt", ".yml", ".yaml")


def slug(text: str) -> str:
    """GitHub's heading anchor (github-slugger): lower case, drop every character
    that is not a letter, mark, number, '_', '-' or space, then spaces -> '-'."""
    out = []
    for ch in text.lower():
        cat = unicodedata.category(ch)
        if ch in "-_ " or cat[0] in "LMN":
            out.append("-" if ch == " " else ch)
    return "".join(out)


def heading_text(raw: str) -> str:
    """The rendered text of a heading's markdown: links -> their text, no code
    ticks, emphasis markers or inline HTML."""
    t = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", raw)
    t = re.sub(r"<[^>]+>", "", t)
    t = t.replace("`", "")
    t = re.sub(r"(\*\*|__|\*)", "", t)
    return t.strip()


def strip_code(lines, blank_spans=True):
    """Yields (line number, line) outside fenced code blocks, with inline code
    spans blanked unless `blank_spans` is false."""
    fence = None
    for n, line in enumerate(lines, 1):
        m = re.match(r"^\s*(```+|~~~+)", line)
        if m:
            if fence is None:
                fence = m.group(1)[0] * 3
            elif line.strip().startswith(fence):
                fence = None
            continue
        if fence is None:
            yield n, re.sub(r"`+[^`]*`+", "``", line) if blank_spans else line


def anchors_of(path: str, cache={}) -> set:
    if path not in cache:
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
        seen = {}
        found = set()
        for _, line in strip_code(lines, blank_spans=False):
            m = re.match(r"^(#{1,6})\s+(.*?)\s*#*\s*$", line)
            if m:
                base = slug(heading_text(m.group(2)))
                k = seen.get(base, 0)
                found.add(base if k == 0 else f"{base}-{k}")
                seen[base] = k + 1
            for a in re.finditer(r"<a\s+(?:id|name)=\"([^\"]+)\"", line):
                found.add(a.group(1))
        cache[path] = found
    return cache[path]


def links_of(lines):
    """(line number, target) of every link and image outside code."""
    for n, line in strip_code(lines):
        for m in re.finditer(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)",
                             line):
            yield n, m.group(1)
        m = re.match(r"^\s{0,3}\[[^\]]+\]:\s+<?(\S+?)>?(\s+\"[^\"]*\")?\s*$", line)
        if m:
            yield n, m.group(1)


def check_target(source: str, root: str, base_dir: str, target: str):
    """None when `target` (relative to base_dir) resolves, else the reason."""
    if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.I):
        return None  # http:, https:, mailto:
    path, _, anchor = target.partition("#")
    full = os.path.normpath(os.path.join(base_dir, path)) if path else source
    if not os.path.abspath(full).startswith(os.path.abspath(root)):
        return f"{path} is outside the repository"
    if not os.path.exists(full):
        return f"{path}: no such file or folder"
    if anchor:
        if not full.endswith(".md"):
            return None  # e.g. a line anchor into a source file: not checked
        if anchor not in anchors_of(full):
            return f"#{anchor}: no such heading in {os.path.relpath(full, root)}"
    return None


def markdown_files(root: str):
    for d, dirs, files in os.walk(root):
        dirs[:] = sorted(x for x in dirs if x not in SKIP_DIRS and not x.startswith("build"))
        for f in sorted(files):
            if f.endswith(".md"):
                yield os.path.join(d, f)


def source_files(root: str):
    for d, dirs, files in os.walk(root):
        dirs[:] = sorted(x for x in dirs if x not in SKIP_DIRS and not x.startswith("build"))
        for f in sorted(files):
            if f.endswith(SOURCE_EXTENSIONS) or f == "run":
                yield os.path.join(d, f)


def main(argv) -> int:
    root = os.path.abspath(argv[1])
    files = [os.path.abspath(f) for f in argv[2:]] or list(markdown_files(root))
    errors = []
    checked = 0
    for md in files:
        with open(md, encoding="utf-8") as f:
            lines = f.read().splitlines()
        for n, target in links_of(lines):
            checked += 1
            why = check_target(md, root, os.path.dirname(md), target)
            if why:
                errors.append(f"{os.path.relpath(md, root)}:{n}: [{target}] {why}")
    if not argv[2:]:
        cite = re.compile(r"(?<![\w/.-])(docs/[\w./-]+\.md)(#[\w-]+)?")
        for src in source_files(root):
            try:
                with open(src, encoding="utf-8") as f:
                    lines = f.read().splitlines()
            except UnicodeDecodeError:
                continue
            for n, line in enumerate(lines, 1):
                for m in cite.finditer(line):
                    checked += 1
                    why = check_target(src, root, root, m.group(1) + (m.group(2) or ""))
                    if why:
                        errors.append(f"{os.path.relpath(src, root)}:{n}: [{m.group(0)}] {why}")
    for e in errors:
        print(e)
    print(f"{checked} links checked, {len(errors)} broken")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
