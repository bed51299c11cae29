"""The project's tooling: benchmarks, sweeps, tuning, the report command, reproduction and the
submission zip. Each command runs from the project's folder as `python -m tools.<name>`."""
