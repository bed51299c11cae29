"""Layer 5, the PDF: the report's markdown set on A4 with fpdf2, in embedded DejaVu fonts.

Text goes through fpdf2's HTML renderer; tables are set by `write_table`, in the largest size at
which no word of a cell breaks; each figure at its fraction of the text width. A heading goes to
the next page rather than stand at the foot of one, and where the last page would hold only a few
lines, the figures are shrunk a little, step by step, until it holds more or the text fits a page less.
"""
import datetime
import itertools
import os
import re
from html import unescape

import markdown
import matplotlib
import numpy as np
from fpdf import FPDF
from fpdf.fonts import FontFace, TextStyle
from PIL import Image

from common import atomic_path

TEXT_WIDTH_PT = 520  # about A4's width less fpdf2's 1 cm margins, in points
FONT_DIR = os.path.join(matplotlib.get_data_path(), "fonts", "ttf")  # DejaVu ships with matplotlib
FONTS = {"dejavu": "DejaVuSans", "dejavu-mono": "DejaVuSansMono"}
STYLE_SUFFIX = {"": "", "B": "-Bold", "I": "-Oblique", "BI": "-BoldOblique"}
BODY_PT = 9
TABLE_PT = (8.0, 7.5, 7.0, 6.5, 6.0)  # a table is set in the largest of these at which no word breaks
CELL_PADDING = (0.5, 1.0)  # mm above and below, left and right of a cell's text
FIT_MARGIN = 0.2  # mm to spare beyond a word's measured width, against rounding in the line breaker
SHORT_HEADER_MM = 25  # a header up to this wide is set on one line when the table has the room
HEADING_KEEP_MM = 40  # a heading with less room than this below it goes to the next page
LAST_PAGE_MM = 40  # a last page holding less than this much text counts as near-empty
FIGURE_SCALES = (1.0, 0.97, 0.94, 0.91, 0.88)  # figure sizes tried, in turn, against a near-empty last page


def html_tables(html):
    """The text of an HTML table's cells: (header, rows), each a list of strings."""
    rows = [[unescape(re.sub("<[^>]+>", "", cell)).strip()
             for cell in re.findall(r"<t[hd][^>]*>(.*?)</t[hd]>", row, flags=re.S)]
            for row in re.findall(r"<tr>(.*?)</tr>", html, flags=re.S)]
    return rows[0], rows[1:]


def text_width(pdf, text, size, bold=False):
    pdf.set_font("dejavu", "B" if bold else "", size)
    return pdf.get_string_width(text)


def column_needs(pdf, header, rows, size):
    """Per column, at font size `size`, in mm with the cell padding: (the width below which a
    word would break; that, widened to set a short header on one line; the width that sets every
    body cell on one line; that, widened to set the header on one line)."""
    padding = 2 * CELL_PADDING[1] + FIT_MARGIN
    needs = []
    for c, title in enumerate(header):
        cells = [row[c] for row in rows if c < len(row)]
        words = [text_width(pdf, word, size, bold=True) for word in title.split()]
        words += [text_width(pdf, word, size) for cell in cells for word in cell.split()]
        least = max(words, default=0) + padding
        title_line = text_width(pdf, title, size, bold=True) + padding
        titled = max(least, title_line) if title_line <= SHORT_HEADER_MM else least
        ideal = max([titled] + [text_width(pdf, cell, size) + padding for cell in cells])
        needs.append((least, titled, ideal, max(ideal, title_line)))
    return needs


def spread(needs, width):
    """Column widths within `width`: the widest level of `column_needs` if it fits in full; else
    the widest level that does, each column then getting a share of the room left in proportion
    to how much more the next level asks of it."""
    levels = [np.array(level, dtype=float) for level in zip(*needs)]
    if levels[-1].sum() <= width:
        return list(levels[-1])
    low, high = next((low, high) for low, high in zip(levels[::-1][1:], levels[::-1]) if low.sum() <= width)
    wish = high - low
    return list(low + (width - low.sum()) * wish / wish.sum())


def table_layout(pdf, header, rows, width):
    """How a table is set: (font size, [(column indices, widths in mm)]).

    The largest size of TABLE_PT at which every word of every cell fits its column; a table too
    wide even at the smallest is split into parts that each repeat the first column.
    """
    for size in TABLE_PT:
        needs = column_needs(pdf, header, rows, size)
        if sum(need[0] for need in needs) <= width:
            return size, [(list(range(len(header))), spread(needs, width))]
    parts = [[0]]
    for c in range(1, len(header)):
        if parts[-1] != [0] and sum(needs[k][0] for k in parts[-1] + [c]) > width:
            parts.append([0])
        parts[-1].append(c)
    if any(sum(needs[k][0] for k in part) > width for part in parts):
        raise ValueError(f"table {header}: a column is wider than the page even at {size:g} pt")
    return size, [(part, spread([needs[k] for k in part], width)) for part in parts]


def write_table(pdf, header, rows):
    """One table, as `table_layout` sets it."""
    size, parts = table_layout(pdf, header, rows, pdf.epw)
    pdf.set_font("dejavu", size=size)
    for columns, widths in parts:
        with pdf.table(col_widths=widths, width=min(sum(widths), pdf.epw), align="LEFT", text_align="LEFT",
                       line_height=1.25 * size * 25.4 / 72, padding=CELL_PADDING,
                       borders_layout="HORIZONTAL_LINES", headings_style=FontFace(emphasis="BOLD")) as table:
            for cells in [header] + rows:
                line = table.row()
                for c in columns:
                    line.cell(cells[c] if c < len(cells) else "")
        pdf.ln(2)
    pdf.set_font("dejavu", size=BODY_PT)


def room_below_heading(pdf, part):
    """The room a heading (the start of `part`) needs below it on its page, in mm: HEADING_KEEP_MM,
    and the whole of a figure that follows it at once, since a figure does not break."""
    figure = re.match(r'<h[1-6]>.*?</h[1-6]>\s*<p><img src="([^"]+)" width="(\d+)">', part, flags=re.S)
    if figure is None:
        return HEADING_KEEP_MM
    with Image.open(figure.group(1)) as image:
        return HEADING_KEEP_MM + float(figure.group(2)) / pdf.k * (image.height / image.width)


def new_pdf():
    """An empty A4 document with the report's fonts (DejaVu Sans and Sans Mono, each with bold and
    oblique styles), margins and fixed date."""
    pdf = FPDF(format="A4")
    # fpdf2's sentinel for "no date": the same logs then give the same bytes.
    pdf.set_creation_date(datetime.datetime(1969, 12, 31, 19, 0, 0, tzinfo=datetime.timezone.utc))
    pdf.set_auto_page_break(True, margin=15)
    for family, stem in FONTS.items():
        for style, suffix in STYLE_SUFFIX.items():
            pdf.add_font(family, style, os.path.join(FONT_DIR, f"{stem}{suffix}.ttf"))
    pdf.add_page()
    pdf.set_font("dejavu", size=BODY_PT)
    return pdf


def render_pdf(html, widths, figure_scale, folder):
    """The FPDF document of the report's HTML, figures (files in folder) at figure_scale times their widths."""
    html = re.sub(r'<img alt="([^"]*)" src="([^"]+)" />',
                  lambda m: f'<img src="{os.path.join(folder, m.group(2))}" '
                            f'width="{round(TEXT_WIDTH_PT * figure_scale * widths.get(m.group(2), 1.0))}">', html)
    pdf = new_pdf()
    # Code in the embedded mono font; <pre> keeps fpdf2's own top margin.
    mono = {"code": FontFace(family="dejavu-mono"), "pre": TextStyle(t_margin=4 + 7 / 30, font_family="dejavu-mono")}
    for part in re.split(r"(<table>.*?</table>)|(?=<h[1-6]>)", html, flags=re.S):
        if part is None or not part.strip():
            continue
        if part.startswith("<table>"):
            write_table(pdf, *html_tables(part))
            continue
        if re.match(r"<h[1-6]>", part) and pdf.y > pdf.page_break_trigger - room_below_heading(pdf, part):
            pdf.add_page()
        pdf.write_html(part, tag_styles=mono)
    return pdf


def write_pdf(markdown_text, path, widths=None):
    """The markdown as a PDF at path, each figure at its fraction of the text width in widths
    (default all); if no step of FIGURE_SCALES fills the last page, the figures keep their size."""
    html = markdown.markdown(markdown_text, extensions=["tables", "fenced_code"])
    renders = (render_pdf(html, widths or {}, scale, os.path.dirname(path)) for scale in FIGURE_SCALES)
    first = next(renders)
    pdf = next((pdf for pdf in itertools.chain([first], renders) if pdf.y - pdf.t_margin >= LAST_PAGE_MM), first)
    with atomic_path(path) as tmp:
        pdf.output(tmp)
