"""The report builder behind `python make_report.py`; pdf holds the PDF layout of its markdown."""
import cpu_pin  # noqa: F401  (first: pins the CPU code paths before numpy and torch load)
