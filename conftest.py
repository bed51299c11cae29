"""pytest: the tests run with the project's pinned CPU code paths, as its scripts do."""
import cpu_pin  # noqa: F401  (before any test module imports numpy or torch)


def pytest_collection_modifyitems(items):
    """Longest first: the acceptance trainings, then the other slow tests, then the rest. Under
    pytest-xdist the long runs then go beside the many short tests instead of after them."""
    def rank(item):
        if item.get_closest_marker("slow") is None:
            return 2
        return 0 if item.originalname == "test_acceptance" else 1
    items.sort(key=rank)
