"""Build the report, answers/answers.md and answers/answers.pdf, from the committed logs.

    python -m tools.make_report

Reads only logs, the blocks and the tuning record, names the command beside each figure and
table, and writes the same files again from the same logs. A missing or partial log stops it
with one line naming the command that makes the log; a claim of the template (report/answers.md.j2)
that the logs no longer bear out stops it with one line naming the claim. The builder is the
package report/.
"""
import argparse
import os
import sys

import plan
from common import HelpFormatter, atomic_path
from report import facts, figures, load, pdf, text

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # the project's folder


def write(path, content):
    with atomic_path(path) as tmp, open(tmp, "w") as f:
        f.write(content)


def build(root):
    """Read root's logs, compute the facts, draw the figures and write the report and the README table."""
    logs = load.read_logs(root)
    found = facts.compute(logs)
    markdown, table = text.render(found, plan)
    before, after = load.read_readme(root)
    answers = os.path.join(root, "answers")
    widths = figures.draw(found, logs, answers)
    write(os.path.join(answers, "answers.md"), markdown)
    pdf.write_pdf(markdown, os.path.join(answers, "answers.pdf"), widths)
    write(os.path.join(root, load.README), before + "\n" + table + "\n" + after)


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
