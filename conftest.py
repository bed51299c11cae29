"""pytest: the tests run with the project's pinned CPU code paths, as its scripts do."""
import cpu_pin  # noqa: F401  (before any test module imports numpy or torch)
