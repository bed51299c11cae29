"""The report builder behind `python -m tools.make_report`, in layers that data flows through one way:

    load     the one place that reads files: the logs the plan's commands wrote, the blocks and
             the tuning record of hyperparameters.yaml, the env definitions, the commands' defaults
    facts    the numbers (and short computed labels) the report states, computed from the logs
    figures  the PNG figures, drawn from the logs and the facts
    text     the markdown: sentence templates filled from the facts, no number typed in
    pdf      the PDF layout of that markdown (fonts, tables that never break a word)

Each module imports only those above it.
"""
import cpu_pin  # noqa: F401  (first: pins the CPU code paths before numpy and torch load)
