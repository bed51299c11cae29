"""Pin the CPU code paths of NumPy, OpenBLAS, MKL and PyTorch, so that a seed means one result.

The same seed trains different weights on two CPUs when the numerical libraries dispatch
different kernels there; each library picks them from an environment variable read when it
first initialises, so this module sets those variables (PINS) before numpy or torch are
imported. Every entry point imports it first. docs/reproducibility.md says what each pin selects,
why, what was checked where, and how `CPU_PIN=off` or `CPU_PIN=NAME,...` turns pins off for
measuring them (`python -m tools.bench_pins`).
"""
import os
import platform
import sys
import warnings

# NumPy 1.26's dispatchable AVX-512 groups; disabling one the CPU lacks is a no-op.
NUMPY_AVX512 = "AVX512F AVX512CD AVX512_KNL AVX512_KNM AVX512_SKX AVX512_CLX AVX512_CNL AVX512_ICL"

PINS = {
    "ATEN_CPU_CAPABILITY": "avx2",
    "MKL_CBWR": "COMPATIBLE",
    "OPENBLAS_CORETYPE": "Haswell",
    "NPY_DISABLE_CPU_FEATURES": NUMPY_AVX512,
}


def cpu_flags():
    """The CPU's feature flags as the kernel lists them (Linux), or None where unknown."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("flags"):
                    return set(line.split(":", 1)[1].split())
    except OSError:
        pass
    return None


def unpinnable_reason():
    """Why the pins cannot run here, or None if they can."""
    if platform.machine().lower() not in ("x86_64", "amd64"):
        return f"the CPU is {platform.machine() or 'unknown'}, not x86-64"
    flags = cpu_flags()
    if flags is None:
        return "the CPU's features are unknown (no /proc/cpuinfo)"
    missing = sorted({"avx2", "fma"} - flags)
    return f"the CPU lacks {' and '.join(flag.upper() for flag in missing)}" if missing else None


def selected_pins(setting):
    """The pins that the CPU_PIN setting keeps: all by default, none for 'off'."""
    if setting is None or setting.strip().lower() in ("", "on", "all"):
        return dict(PINS)
    if setting.strip().lower() in ("off", "none", "0"):
        return {}
    names = [name.strip() for name in setting.split(",") if name.strip()]
    unknown = sorted(set(names) - set(PINS))
    if unknown:
        raise ValueError(f"CPU_PIN names unknown pin(s) {', '.join(unknown)}; known: {', '.join(PINS)}")
    return {name: PINS[name] for name in names}


def late_differences():
    """Pinned settings that a library imported before this module is not running with."""
    differences = []
    if "numpy" in sys.modules and "NPY_DISABLE_CPU_FEATURES" in APPLIED:
        from numpy.core._multiarray_umath import __cpu_features__
        if __cpu_features__.get("AVX512F"):
            differences.append("NumPy's AVX-512 loops")
        if "OPENBLAS_CORETYPE" in APPLIED:
            differences.append("OpenBLAS's core type")
    if "torch" in sys.modules and "ATEN_CPU_CAPABILITY" in APPLIED:
        import torch
        if torch.backends.cpu.get_cpu_capability().lower() != APPLIED["ATEN_CPU_CAPABILITY"]:
            differences.append("PyTorch's CPU capability")
    return differences


def apply():
    """Set the selected pins in os.environ; returns the dict of what was set."""
    try:
        pins = selected_pins(os.environ.get("CPU_PIN"))
    except ValueError as exc:
        warnings.warn(f"{exc}; pinning everything", stacklevel=3)
        pins = dict(PINS)
    reason = unpinnable_reason() if pins else None
    if reason is not None:
        warnings.warn(f"CPU code paths not pinned ({reason}): a seed may train other weights "
                      "here than on an x86-64 CPU with AVX2", stacklevel=3)
        return {}
    os.environ.update(pins)
    return pins


APPLIED = apply()
_late = late_differences()
if _late:
    warnings.warn(f"numpy or torch was imported before this project, so {' and '.join(_late)} "
                  "could not be pinned; import the project's modules first for results that "
                  "match other machines", stacklevel=2)
