"""Layer 4, text: the report's markdown, the template report/answers.md.j2 filled from the facts.

Numbers come in through the filter `f` (a format spec); `config` writes a block's changed values,
`yaml` a block. A claim of the template that the facts do not bear out is a `ClaimError`, whose
message is one line naming the claim, the numbers it was given and the template's line.
"""
import math
import os
import traceback

import jinja2
import yaml

TEMPLATE = "answers.md.j2"


class ClaimError(Exception):
    """A sentence of the template no longer holds for the facts."""


def shown(value):
    """A figure of a claim's message, floats to four digits."""
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {shown(v)}" for k, v in value.items()) + "}"
    return "[" + ", ".join(map(shown, value)) + "]" if isinstance(value, (list, tuple)) else str(value)


def claim(sentence, holds, **numbers):
    if not holds:
        figures = ", ".join(f"{name}={shown(value)}" for name, value in numbers.items())
        raise ClaimError(f'the claim "{sentence}" does not hold ({figures})')
    return ""


def fmt(value, spec=""):
    """value in the format spec; a missing figure (None) as a table shows it, '-'."""
    return "-" if value is None else format(value, spec)


def config(changes):
    """A trial's changes from a block, 'lr=0.001, obs_norm=False'; '-' without a config."""
    if changes is None:
        return "-"
    text = ", ".join(f"{k}={round(v, 5) if isinstance(v, float) else v}" for k, v in changes.items())
    return text or "(the final block)"


def render(facts, plan):
    """(the report's markdown, the README's results table), from the template's one rendering."""
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(os.path.dirname(os.path.abspath(__file__))),
                             undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True,
                             keep_trailing_newline=True, extensions=["jinja2.ext.do"])
    env.filters.update(f=fmt, config=config,
                       yaml=lambda block: yaml.safe_dump(block, sort_keys=False, default_flow_style=None).strip())
    env.globals.update(claim=claim, exp=math.exp)
    template = env.get_template(TEMPLATE)
    try:
        module = template.make_module({"f": facts, "plan": plan})
        return str(module), str(module.results_table())
    except ClaimError as exc:
        line = next(template.get_corresponding_lineno(frame.lineno)
                    for frame in reversed(traceback.extract_tb(exc.__traceback__)) if frame.filename.endswith(TEMPLATE))
        raise ClaimError(f"{exc}; reword the sentence after it, report/{TEMPLATE} line {line}") from None
