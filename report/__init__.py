"""The report builder behind `python -m tools.make_report`, in layers that data flows through one way:

    load     the one place that reads files: the logs the plan's commands wrote, the blocks and
             the tuning record of hyperparameters.yaml, the commands' defaults from their source,
             the README around its results table (`read_readme`)
    facts    typed records of the numbers the report states, computed from the logs
    figures  the PNG figures, drawn from the logs and the facts
    text     answers.md.j2, the report as a Jinja2 template, filled from the facts; its claims
    pdf      the PDF layout of that markdown (fonts, tables that never break a word)

Each module imports only those above it. None imports torch or gymnasium.
"""
import cpu_pin  # noqa: F401  (first: pins the CPU code paths before numpy loads)
