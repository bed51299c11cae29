"""Build the report, answers/answers.md and answers/answers.pdf, from the committed logs.

    python -m tools.make_report

Reads only files that the commands of the experiment plan (plan.py) wrote, and names the command
beside each figure and table; --help lists the logs it reads with their commands. Rerunning it on
the same logs rewrites the same files. A missing or partial log stops it with one line naming
the command that makes the log. The builder is the package report/, in layers that data flows
through one way: load -> facts -> figures -> text -> pdf (see report/__init__.py).
"""
import cpu_pin  # noqa: F401  (first: pins the CPU code paths before numpy and torch load)
import argparse
import os
import sys

import gymnasium  # noqa: F401  (before common: importing it later would put its warning filters ahead of common's)

from common import HelpFormatter, atomic_path
from report import facts, figures, load, pdf, text

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # the project's folder
README_MARKERS = ("<!-- results:begin -->", "<!-- results:end -->")


def update_readme(path, table):
    """Put the results table between the README's markers."""
    begin, end = README_MARKERS
    with open(path) as f:
        readme = f.read()
    if begin not in readme or end not in readme:
        raise load.LogError(f"{os.path.relpath(path)} lacks the {begin} ... {end} markers")
    head, rest = readme.split(begin, 1)
    tail = rest.split(end, 1)[1]
    with atomic_path(path) as tmp, open(tmp, "w") as f:
        f.write(head + begin + "\n" + table + "\n" + end + tail)


def build(root):
    """Read root's logs, compute the facts, draw the figures and write the report and the README table."""
    logs = load.read_logs(root)
    found = facts.compute(logs)
    answers = os.path.join(root, "answers")
    widths = figures.draw(logs, found, answers)
    markdown = text.markdown(found)
    with atomic_path(os.path.join(answers, "answers.md")) as tmp, open(tmp, "w") as f:
        f.write(markdown)
    pdf.write_pdf(markdown, os.path.join(answers, "answers.pdf"), widths)
    update_readme(os.path.join(root, "README.md"), text.results_table(found))


def main(argv=None, root=ROOT):
    summary, details = __doc__.split("\n\n", 1)
    details += "\nLogs read, each with what writes it:\n" + "\n".join(f"  {made}\n      {by}"
                                                                      for made, by in load.logs_read())
    parser = argparse.ArgumentParser(description=summary, epilog=details, formatter_class=HelpFormatter)
    parser.parse_args(argv)
    try:
        build(root)
    except load.LogError as exc:
        print(f"make_report: {exc}", file=sys.stderr)
        return 1
    print("wrote answers/answers.md, answers/answers.pdf and the results table of README.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
