"""Build the report, answers/answers.md and answers/answers.pdf, from the committed logs.

    python -m tools.make_report

Reads only logs, the blocks and the tuning record, names the command beside each figure and
table, and writes the same files again from the same logs. A missing or partial log stops it
with one line naming the command that makes the log; a claim of the template (report/answers.md.j2)
that the logs no longer bear out stops it with one line naming the claim. The builder is the
package report/, in layers that data flows through one way: load -> facts -> figures -> text -> pdf.
"""
import argparse
import os
import sys

import plan
from common import HelpFormatter, atomic_path
from report import facts, figures, load, pdf, text

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # the project's folder
README_MARKERS = ("<!-- results:begin -->", "<!-- results:end -->")


def write(path, content):
    with atomic_path(path) as tmp, open(tmp, "w") as f:
        f.write(content)


def build(root):
    """Read root's logs, compute the facts, draw the figures and write the report and the README table."""
    logs = load.read_logs(root)
    found = facts.compute(logs)
    markdown, table = text.render(found, plan)
    readme = os.path.join(root, "README.md")
    with open(readme) as f:
        head, begin, rest = f.read().partition(README_MARKERS[0])
    if not begin or README_MARKERS[1] not in rest:
        raise load.LogError(f"README.md lacks the {' ... '.join(README_MARKERS)} markers")
    answers = os.path.join(root, "answers")
    widths = figures.draw(found, logs, answers)
    write(os.path.join(answers, "answers.md"), markdown)
    pdf.write_pdf(markdown, os.path.join(answers, "answers.pdf"), widths)
    write(readme, head + begin + "\n" + table + "\n" + README_MARKERS[1] + rest.split(README_MARKERS[1], 1)[1])


def main(argv=None, root=ROOT):
    summary, details = __doc__.split("\n\n", 1)
    parser = argparse.ArgumentParser(description=summary, epilog=details, formatter_class=HelpFormatter)
    parser.parse_args(argv)
    try:
        build(root)
    except (load.LogError, text.ClaimError) as exc:
        print(f"make_report: {exc}", file=sys.stderr)
        return 1
    print("wrote answers/answers.md, answers/answers.pdf and the results table of README.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
