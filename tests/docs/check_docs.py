#!/usr/bin/env python3
"""The documentation's checks: every shown output is what its command prints, and every
repository path the pages name exists.

    check_docs.py outputs --build BUILD [--update] [PAGE.md ...]
    check_docs.py paths [PAGE.md ...]

Pages are README.md and docs/*.md unless named. A fenced block whose first line starts with
`$ ` is a shown session: each `$ ` line (continued by a trailing backslash) is a command, the
lines up to the next one its output, stdout and stderr together. `outputs` runs a page's
sessions in order in one scratch folder (build/tests/docs/<page>), where `build` is the build
tree and every top-level entry of the repository is reachable under its own name, and compares
each output with the block after masking what varies from run to run (MASKS, below). A command
that exits non-zero fails the check unless its block shows that (`cmd || echo "exit status $?"`).
A comment on the line before a block changes how it is read:

    <!-- docs-check: excerpt -->   the shown lines (a `...` line marks a gap) are some of the
                                   output's lines, in order
    <!-- docs-check: not-run -->   not run: one run's figures (a benchmark), and the page says so

`--update` rewrites each shown output from its command (an excerpt's lines from the output's
lines of the same shape), so that a change of output is reviewed as a diff of the pages.
"""
import argparse
import concurrent.futures
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
MARKER = re.compile(r"^<!--\s*docs-check:\s*(excerpt|not-run)\s*-->\s*$")
FENCE = re.compile(r"^(```+|~~~+)")

# What varies from run to run, written once: each pattern's match is replaced by its mask in the
# shown and the actual output alike before they are compared. Wall and CPU times, rates, thread
# counts and load are the machine's; dates and revisions the build's; a progress line (stderr,
# for runs over a second) appears or not with the machine's speed.
MASKS = [
    (re.compile(r"^\S+: \d+/\d+ \(\d+%\), .* elapsed, about .* left$"), None),
    (re.compile(r"(?<=; )\d+(\.\d+)? s$"), "<time> s"),
    (re.compile(r"(?<=wall time: )\d+(\.\d+)? s, \d+ configurations/s"), "<time>"),
    (re.compile(r"\d+(\.\d+)? s (wall|CPU)"), r"<time> s \1"),
    (re.compile(r"\b\d+ (threads?|cores?)\b"), r"<n> \1"),
    (re.compile(r"load average.*"), "load average <load>"),
    (re.compile(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ"), "<date>"),
    (re.compile(r"(?<=git_revision = )\S+"), "<revision>"),
]


def mask(line):
    """The line as compared: what varies masked; None for a line that is dropped."""
    line = line.rstrip()
    for pattern, replacement in MASKS:
        if replacement is None:
            if pattern.search(line):
                return None
        else:
            line = pattern.sub(replacement, line)
    return line


def masked(lines):
    result = [m for m in map(mask, lines) if m is not None]
    while result and not result[-1]:
        result.pop()
    return result


def shape(line):
    """A line with its numbers taken out: an excerpt's line is updated from the output's line of
    the same shape."""
    return re.sub(r"[-+]?\d+(\.\d+)?([eE][-+]?\d+)?", "#", mask(line) or "")


def pages(named):
    if named:
        return [Path(p).resolve() for p in named]
    return [REPO / "README.md"] + sorted((REPO / "docs").glob("*.md"))


class Block:
    """A fenced block of a page: its content lines [begin, end) and how it is read."""

    def __init__(self, begin, end, marker):
        self.begin, self.end, self.marker = begin, end, marker


def blocks(lines):
    found, i = [], 0
    while i < len(lines):
        fence = FENCE.match(lines[i])
        if not fence:
            i += 1
            continue
        j = i + 1
        while j < len(lines) and not lines[j].startswith(fence.group(1)):
            j += 1
        k = i - 1
        while k >= 0 and not lines[k].strip():
            k -= 1
        marker = MARKER.match(lines[k]) if k >= 0 else None
        found.append(Block(i + 1, j, marker.group(1) if marker else None))
        i = j + 1
    return found


def sessions(lines, block):
    """The block's commands: (command, first output line, end of its output), or [] where the
    block shows no session."""
    content = range(block.begin, block.end)
    if not content or not lines[block.begin].startswith("$ "):
        return []
    result, i = [], block.begin
    while i < block.end:
        command = lines[i][2:]
        while command.endswith("\\") and i + 1 < block.end:
            i += 1
            command = command[:-1] + "\n" + lines[i]
        j = i + 1
        while j < block.end and not lines[j].startswith("$ "):
            j += 1
        result.append((command, i + 1, j))
        i = j
    return result


def scratch_folder(build, page):
    folder = build / "tests" / "docs" / page.relative_to(REPO).as_posix().replace("/", "_")
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    (folder / "build").symlink_to(build)
    # The repository's own entries only: what a user's runs left at the top (the README's first
    # command writes scan.h5 and fixed_points.h5 there) must not reach the pages' sessions.
    for name in tracked_top_level():
        if name != "build" and not name.startswith("build-"):
            (folder / name).symlink_to(REPO / name)
    return folder


def tracked_top_level():
    listed = subprocess.run(["git", "-C", str(REPO), "ls-files", "-z"], capture_output=True)
    if listed.returncode != 0:
        raise SystemExit(f"check_docs: cannot list the repository's files: {listed.stderr.decode().strip()}")
    return sorted({path.split("/", 1)[0] for path in listed.stdout.decode().split("\0") if path})


def run(command, folder):
    env = dict(os.environ, LC_ALL="C", COLUMNS="100", MPLCONFIGDIR=str(folder / ".matplotlib"), PYTHONDONTWRITEBYTECODE="1")
    proc = subprocess.run(["bash", "-o", "pipefail", "-c", command], cwd=folder, env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, timeout=300)
    text = proc.stdout.decode(errors="replace").replace(str(folder), ".")
    return proc.returncode, text.splitlines()


def excerpt_matches(shown, actual):
    """Whether the shown lines (gaps as `...`) are some of the actual lines, in order; and the
    shown lines updated from the actual lines of the same shape."""
    updated, position, ok = [], 0, True
    actual_masked = [mask(a) for a in actual]
    for line in shown:
        if line.strip() == "...":
            updated.append(line)
            continue
        want = mask(line)
        found = next((i for i in range(position, len(actual)) if actual_masked[i] == want), None)
        if found is None:
            ok = False
            same = next((i for i in range(position, len(actual)) if shape(actual[i]) == shape(line)), None)
            updated.append(actual[same] if same is not None else line)
            position = same + 1 if same is not None else position
        else:
            updated.append(actual[found])
            position = found + 1
    return ok, updated


def check_page(page, build, update):
    """Runs the page's sessions; returns its failures and, with update, writes the page."""
    lines = page.read_text().split("\n")
    failures, replacements = [], []
    folder = None
    name = page.relative_to(REPO)
    for block in blocks(lines):
        if block.marker == "not-run":
            continue
        for command, begin, end in sessions(lines, block):
            folder = folder or scratch_folder(build, page)
            status, actual = run(command, folder)
            shown = lines[begin:end]
            where = f"{name}:{begin}: $ {command.splitlines()[0]}"
            if status != 0:
                failures.append(f"{where}\n  exited with status {status}:\n" + "\n".join("  | " + a for a in actual))
                continue
            if block.marker == "excerpt":
                ok, updated = excerpt_matches(shown, actual)
            else:
                ok, updated = masked(shown) == masked(actual), [a.rstrip() for a in actual]
                while updated and not updated[-1]:
                    updated.pop()
            if not ok:
                diff = "\n".join(f"  shown:  {s}" for s in shown) + "\n" + "\n".join(f"  output: {a}" for a in actual)
                failures.append(f"{where}\n  output differs from the page:\n{diff}")
            replacements.append((begin, end, updated))
    if update and replacements:
        for begin, end, updated in reversed(replacements):
            lines[begin:end] = updated
        page.write_text("\n".join(lines))
    return failures


def check_outputs(args):
    build = Path(args.build).resolve()
    if not (build / "CMakeCache.txt").is_file():
        sys.exit(f"check_docs.py: error: {build} is not a build tree (no CMakeCache.txt)")
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda p: (p, check_page(p, build, args.update)), pages(args.pages)))
    failures = [f for _, page_failures in results for f in page_failures]
    for page, page_failures in results:
        print(f"{page.relative_to(REPO)}: {'updated' if args.update else ('ok' if not page_failures else 'FAILED')}")
    for failure in failures:
        print(failure)
    return 1 if failures and not args.update else 0


# A path of the repository as the pages name it: a top-level folder and what follows.
TOP = "apps|include|src|tests|data|docs|examples|python|cmake|\\.ci"
PATH = re.compile(r"(?<![\w./<>$-])((?:\.\./)*(?:" + TOP + r")/[\w./+*-]*)")
OUTSIDE = re.compile(r"(?<![\w./-])(\.\./[\w./-]+)")
LINK = re.compile(r"\]\(([^)\s]+)\)")
SOURCE_NAME = re.compile(r"`([\w-]+\.(?:hpp|cpp|py))`")


def check_paths(args):
    failures = []
    sources = {p.name for p in REPO.rglob("*") if p.suffix in (".hpp", ".cpp", ".py") and "build" not in p.parts}
    for page in pages(args.pages):
        name = page.relative_to(REPO)
        for number, line in enumerate(page.read_text().split("\n"), 1):
            for target in LINK.findall(line):
                if re.match(r"[a-z]+:", target) or target.startswith("#"):
                    continue
                path = (page.parent / target.split("#")[0]).resolve()
                if REPO not in path.parents and path != REPO or not path.exists():
                    failures.append(f"{name}:{number}: link to {target}: no such file in the repository")
            text = LINK.sub("]()", line)
            for token in sorted(set(PATH.findall(text) + OUTSIDE.findall(text))):
                path = (REPO / token.split("*")[0]).resolve()
                if REPO not in path.parents or not path.exists():
                    failures.append(f"{name}:{number}: {token}: no such path in the repository")
            for source in SOURCE_NAME.findall(line):
                if source not in sources:
                    failures.append(f"{name}:{number}: {source}: no such file in the repository")
    for failure in failures:
        print(failure)
    print(f"paths: {len(pages(args.pages))} pages, {len(failures)} missing")
    return 1 if failures else 0


def main():
    parser = argparse.ArgumentParser(description="the documentation's checks")
    sub = parser.add_subparsers(dest="check", required=True)
    outputs = sub.add_parser("outputs", help="run each shown session and compare its output")
    outputs.add_argument("--build", required=True, help="the build tree that build/ stands for")
    outputs.add_argument("--update", action="store_true", help="rewrite the shown outputs from the commands")
    outputs.add_argument("pages", nargs="*")
    paths = sub.add_parser("paths", help="check that every repository path named exists")
    paths.add_argument("pages", nargs="*")
    args = parser.parse_args()
    return check_outputs(args) if args.check == "outputs" else check_paths(args)


if __name__ == "__main__":
    sys.exit(main())
