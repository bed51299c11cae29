"""Helpers shared by the project's scripts: atomic files, CSV logs, plots, progress, flag checks.

Every file a script produces goes through `atomic_path`, so an interrupted run never leaves
a half-written model, log or figure behind: the data goes to a temporary file beside the
target, and the target is replaced in one rename.
"""
import cpu_pin  # noqa: F401  (first: pins the CPU code paths before numpy and torch load)
import argparse
import contextlib
import csv
import math
import os
import subprocess
import sys
import tempfile
import time
import warnings

import matplotlib

matplotlib.use("Agg")  # never open a window: the scripts run on headless machines too
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
from tqdm import tqdm  # noqa: E402

# Headless rendering for GIFs: MuJoCo reads MUJOCO_GL when it is first imported, so it is set
# here, before any env exists; pygame (CartPole, LunarLander) draws into a dummy video driver.
if not os.environ.get("DISPLAY"):
    os.environ.setdefault("MUJOCO_GL", "egl")
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")

# The handout pins CartPole-v0; gymnasium's nudge towards v1 would only add noise to every run.
warnings.filterwarnings("ignore", message=r".*CartPole-v0 is out of date")


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside `path`; on success rename it onto `path`."""
    path = os.fspath(path)
    folder = os.path.dirname(path) or "."
    os.makedirs(folder, exist_ok=True)
    stem, ext = os.path.splitext(os.path.basename(path))
    fd, tmp = tempfile.mkstemp(prefix=f".{stem}.", suffix=ext, dir=folder)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give the file the usual mode
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def tracked_by_git(paths):
    """The paths among `paths` that exist and that git tracks; none where git or a repository is absent."""
    tracked = []
    for path in paths:
        folder, name = os.path.split(os.path.abspath(path))
        try:
            found = subprocess.run(["git", "-C", folder, "ls-files", "--error-unmatch", "--", name],
                                   capture_output=True, timeout=30).returncode == 0
        except (OSError, subprocess.SubprocessError):
            found = False
        if found and os.path.exists(path):
            tracked.append(path)
    return tracked


def note_overwrite(paths):
    """Before a run replaces files that git tracks, say so in one line, with the command that restores them."""
    tracked = [os.path.relpath(path) for path in tracked_by_git(paths)]
    if tracked:
        print(f"note: this run overwrites {', '.join(tracked)}, which git tracks; to get the committed "
              f"files back: git checkout -- {' '.join(tracked)}", flush=True)


def write_csv(path, rows):
    """Write a list of dicts (all with the same keys) as a CSV file, atomically."""
    if not rows:
        raise ValueError(f"write_csv: no rows to write to {path}")
    with atomic_path(path) as tmp, open(tmp, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def _cell(text):
    """One CSV cell back as what `write_csv` wrote: None, bool, int, float, or the text itself."""
    if text == "":
        return None
    if text in ("True", "False"):
        return text == "True"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def read_csv(path):
    """Read a CSV written by `write_csv`: cells come back with the type they were written with
    (integers, floats, booleans; an empty cell is None). ValueError for a row with more or fewer
    cells than the header, as a file cut short leaves its last row."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows = []
        for row in reader:
            if None in row or None in row.values():  # DictReader's marks of extra and of missing cells
                cells = sum(v is not None for k, v in row.items() if k is not None) + len(row.get(None, []))
                raise ValueError(f"{path}: line {reader.line_num} has {cells} cells where the header has "
                                 f"{len(reader.fieldnames)}")
            rows.append({k: _cell(v) for k, v in row.items()})
        return rows


def value_label(value):
    """The CSV spelling of a hyperparameter value (read back as a float where it is one)."""
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else str(value).lower()


def changes_from_block(config, block, defaults):
    """{name: the config's value} where a config ran otherwise than an env's block would. A name
    that only one of them sets counts at its default in `defaults` (ppo.train's), so a key the
    config left out is a change when the block sets it otherwise. The seed is left out: runs over
    seeds name theirs."""
    def value(settings, name):
        setting = settings.get(name, defaults.get(name))
        # A new list, also for a list: yaml gives lists and defaults are tuples, and a list shared
        # with the trial's config would be written as a yaml alias.
        return list(setting) if isinstance(setting, (list, tuple)) else setting

    names = [name for name in dict.fromkeys([*config, *block]) if name != "seed"]
    return {name: value(config, name) for name in names if value(config, name) != value(block, name)}


def first_reaching(history, target):
    """The metrics of the first iteration whose rolling 100-episode mean reached target, or None."""
    return next((metrics for metrics in history if metrics["mean_return"] >= target), None)


def first_above(rewards, target):
    """Index of the first reward above `target`, or None."""
    return next((t for t, r in enumerate(rewards) if r > target), None)


def save_figure(fig, path):
    """Save a matplotlib figure atomically and close it."""
    ext = os.path.splitext(path)[1].lstrip(".") or "png"
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=ext, dpi=110, bbox_inches="tight")
    plt.close(fig)


def plot_curve(y, path, title, xlabel, ylabel, x=None, target=None):
    """One learning curve, with the handout's target as a dashed line."""
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(range(len(y)) if x is None else x, y, marker="o" if len(y) <= 50 else None)
    if target is not None:
        ax.axhline(target, color="gray", linestyle="--", label=f"target {target:g}")
        ax.legend(loc="lower right")
    ax.set(title=title, xlabel=xlabel, ylabel=ylabel)
    ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    ax.grid(alpha=0.3)
    save_figure(fig, path)


def record_gif(env_id, act, path, seed=0, frame_skip=2, max_frames=300, shrink=2):
    """Run one whole episode of `act` (observation -> action) on env_id, reset with `seed`, and
    save it as a GIF; returns (the episode's total reward, its number of steps).

    The episode runs to its end, by termination or the env's time limit (LunarLander-v2's is
    1000 steps). The file stays small: frames at 1/`shrink` resolution, taken every k-th step,
    k = frame_skip doubling whenever more than max_frames would be kept; each frame is shown for
    k steps of the env's render_fps, so the GIF plays at the env's own speed. Renders off-screen
    (rgb_array; see the headless settings at the top of this module).
    """
    import gymnasium as gym
    import imageio

    env = gym.make(env_id, render_mode="rgb_array")
    obs, _ = env.reset(seed=seed)
    frames, stride, total, steps, done = [env.render()[::shrink, ::shrink]], frame_skip, 0.0, 0, False
    while not done:
        obs, reward, terminated, truncated, _ = env.step(act(obs))
        total += float(reward)
        steps += 1
        done = terminated or truncated
        if steps % stride == 0:
            frames.append(env.render()[::shrink, ::shrink])
            if len(frames) > max_frames:  # frame k shows step k * stride: keep every other one
                frames, stride = frames[::2], 2 * stride
    if steps % stride:
        frames.append(env.render()[::shrink, ::shrink])  # the episode's last state
    fps = env.metadata.get("render_fps", 50)
    env.close()
    with atomic_path(path) as tmp:
        imageio.mimsave(tmp, frames, format="GIF", duration=1000 * stride / fps, loop=0)
    return total, steps


class Progress:
    """Progress over `iterable`: a tqdm bar on a terminal; where the output is captured (a file,
    a pipe, CI), one plain, flushed line every `every` steps instead (default: a tenth of the run),
    with the same figures, since a bar's carriage-return updates make a log one unreadable line.

        bar = Progress(range(epochs), "CartPole-v0", unit="iter")
        for iteration in bar:
            ...
            bar.set_postfix(mean_return="23.4")   # the bar's figures, and the next line's

    enabled=False shows neither. Both go to stderr, as tqdm's bar does.
    """

    def __init__(self, iterable, desc, total=None, unit="it", every=None, enabled=True, leave=True,
                 stream=None):
        self.iterable, self.desc, self.unit = iterable, desc, unit
        self.total = len(iterable) if total is None else total
        self.every = every or max(1, math.ceil(self.total / 10))
        self.stream = sys.stderr if stream is None else stream
        on_terminal = enabled and self.stream.isatty()
        self.bar = tqdm(total=self.total, desc=desc, unit=unit, leave=leave, file=self.stream) if on_terminal else None
        self.lines = enabled and not on_terminal
        self.figures, self.done, self.start = {}, 0, time.perf_counter()

    def set_postfix(self, **figures):
        self.figures = figures
        if self.bar is not None:
            self.bar.set_postfix(figures, refresh=False)

    def __iter__(self):
        try:
            for item in self.iterable:
                yield item  # the loop's body runs here, and may set the figures
                self.done += 1
                if self.bar is not None:
                    self.bar.update()
                elif self.lines and (self.done % self.every == 0 or self.done == self.total):
                    self.line()
        finally:  # also when the loop stops early
            if self.bar is not None:
                self.bar.close()

    def line(self):
        figures = "".join(f", {name}={value}" for name, value in self.figures.items())
        print(f"{self.desc}: {self.done}/{self.total} {self.unit} ({100 * self.done / self.total:.0f}%), "
              f"{time.perf_counter() - self.start:.1f} s{figures}", file=self.stream, flush=True)


def parse_seeds(text):
    """'0-9' -> [0..9]; '1,4,7' -> [1, 4, 7]; '3' -> [3]. ValueError if malformed or negative."""
    seeds = []
    try:
        for part in text.split(","):
            first, _, last = part.partition("-")
            seeds.extend(range(int(first), int(last or first) + 1))
    except ValueError:
        raise ValueError(f"{text!r} is not a seed list like 0-19 or 0,4,7") from None
    if not seeds:
        raise ValueError(f"{text!r} names no seed (write the lower end first, as in 0-19)")
    return seeds


def failure_upper_bound(failures, trials, confidence=0.95):
    """One-sided Clopper-Pearson upper confidence bound on a failure rate seen `failures` times in
    `trials`: the rate p at which `failures` or fewer in `trials` has probability 1 - confidence.
    0 of 100 bounds it at 1 - 0.05 ** (1 / 100) = 2.95%; the bound of `trials` failures is 1."""
    if not 0 <= failures <= trials or trials < 1:
        raise ValueError(f"failure_upper_bound: {failures} failures in {trials} trials")
    if failures == trials:
        return 1.0

    def at_most(p):  # P(X <= failures) for X ~ Binomial(trials, p); falls as p grows
        return sum(math.comb(trials, k) * p ** k * (1 - p) ** (trials - k) for k in range(failures + 1))

    low, high = failures / trials, 1.0
    for _ in range(60):  # bisection to well below any printed digit
        middle = (low + high) / 2
        low, high = (middle, high) if at_most(middle) > 1 - confidence else (low, middle)
    return (low + high) / 2


def seed_list(text):
    """argparse type for `parse_seeds`."""
    try:
        return parse_seeds(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """--help that shows every option's default: "(default: X)" is added to each option that takes
    a value, unless its help says in words what happens without it ("(default: no GIF)"); a
    required option says so. The description and epilog keep their line breaks, so a script's
    docstring reads as written."""

    def _get_help_string(self, action):
        text = action.help or ""
        if action.required:
            return text + " (required)"
        if "(default" in text or action.default in (None, argparse.SUPPRESS) or action.nargs == 0:
            return text
        return text + " (default: %(default)s)"


def fail(message, code=2):
    """End a script with a one-line error instead of a traceback."""
    print(f"error: {message}", file=sys.stderr)
    sys.exit(code)


def run_command(body, interrupted="interrupted"):
    """body()'s exit code; a ValueError or Ctrl-C ends the script with one line instead of a traceback."""
    try:
        return body()
    except ValueError as exc:
        fail(str(exc))
    except KeyboardInterrupt:
        fail(interrupted, code=130)


def _checked(kind, name, predicate):
    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a valid {kind.__name__}") from None
        if not predicate(value):
            raise argparse.ArgumentTypeError(f"{text!r} must be {name}")
        return value

    parse.__name__ = kind.__name__  # argparse names the type in its messages
    return parse


positive_int = _checked(int, "a positive integer", lambda v: v > 0)
nonnegative_int = _checked(int, "a non-negative integer", lambda v: v >= 0)
positive_float = _checked(float, "a positive number", lambda v: v > 0)
