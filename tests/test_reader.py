"""Read the report as a reader would: the HTML in headless Chromium, the PDF as page images.

Chromium (Debian's `chromium`) and pdftoppm (`poppler-utils`) are installed by .ci/run; where a
machine lacks them these tests skip and say why, and under CI they fail (real_parts.needs)."""

import re
import shutil
import subprocess

import pandas as pd
from pypdf import PdfReader
from real_parts import needs

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
PDFTOPPM = shutil.which("pdftoppm")

# Appended to a copy of the report: after load, record how many images there are and how many
# decoded to a picture with a size, where --dump-dom can read it.
PROBE = """<script>
window.addEventListener("load", () => {
  const images = Array.from(document.images);
  const loaded = images.filter(image => image.complete && image.naturalWidth > 0);
  document.body.setAttribute("data-images", images.length + "/" + loaded.length);
});
</script>"""


def _dump_dom(page, tmp_path, *options):
    """The DOM of *page* after load in headless Chromium (its own profile under *tmp_path*)."""
    return subprocess.run(
        [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
         "--no-first-run", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", f"--user-data-dir={tmp_path / 'profile'}", *options,
         "--virtual-time-budget=15000", "--dump-dom", page.as_uri()],
        capture_output=True, text=True, timeout=120)


@needs(CHROMIUM is not None, "Debian's chromium (package chromium)")
def test_every_figure_loads_in_headless_chromium(small_run, tmp_path):
    html = (small_run / "results" / "report" / "report.html").read_text()
    page = tmp_path / "report.html"
    page.write_text(html.replace("</body>", PROBE + "</body>"))
    process = _dump_dom(page, tmp_path)
    match = re.search(r'data-images="(\d+)/(\d+)"', process.stdout)
    assert match, process.stderr[-2000:]
    total, loaded = map(int, match.groups())
    assert total == html.count("<img ") >= 8
    assert loaded == total


# Appended to a page of every figure's SVG inline: each figure's texts whose box, as the
# browser lays them out in its own fonts, leaves the figure's canvas (its viewBox, in pt).
TEXT_PROBE = """<script>
window.addEventListener("load", () => {
  const outside = [];
  document.querySelectorAll("svg[data-figure]").forEach(svg => {
    const canvas = svg.getBoundingClientRect(), box = svg.viewBox.baseVal;
    const scale = box.width / canvas.width;
    svg.querySelectorAll("text").forEach(text => {
      const r = text.getBoundingClientRect();
      const edges = [(r.left - canvas.left) * scale, (r.top - canvas.top) * scale,
                     box.width - (r.right - canvas.left) * scale,
                     box.height - (r.bottom - canvas.top) * scale];
      if (Math.min(...edges) < -0.5) {
        outside.push(svg.dataset.figure + ": " + text.textContent.trim() + " by "
                     + (-Math.min(...edges)).toFixed(1) + " pt");
      }
    });
  });
  document.body.setAttribute("data-outside", JSON.stringify(outside));
  document.body.setAttribute("data-figures", document.querySelectorAll("svg[data-figure]").length);
});
</script>"""


@needs(CHROMIUM is not None, "Debian's chromium (package chromium)")
def test_no_text_of_a_figure_lies_outside_its_canvas(small_run, tmp_path):
    """Every figure's SVG inline in a page, as Chromium lays its texts out (DejaVu Sans, as
    matplotlib measures them): each text's box lies within the figure's canvas (½ pt of
    slack), so no label, title or legend is cut off where the SVG is shown (the figures are
    drawn once, uncropped: their layout must keep every text inside)."""
    figures = sorted((small_run / "results" / "figures").glob("*.svg"))
    inline = [re.sub(r"^.*?<svg ", f'<svg data-figure="{path.stem}" ', path.read_text(), count=1,
                     flags=re.S) for path in figures]
    page = tmp_path / "figures.html"
    page.write_text("<!DOCTYPE html><html><body>" + "".join(
        f"<div>{svg}</div>" for svg in inline) + TEXT_PROBE + "</body></html>")
    process = _dump_dom(page, tmp_path)
    counted = re.search(r'data-figures="(\d+)"', process.stdout)
    assert counted, process.stderr[-2000:]
    assert int(counted.group(1)) == len(figures) >= 15
    outside = re.search(r'data-outside="(.*?)"', process.stdout).group(1)
    assert outside == "[]", outside.replace("&quot;", '"')


@needs(PDFTOPPM is not None, "pdftoppm (Debian's poppler-utils)")
def test_pdf_pages_render_to_images(small_run, tmp_path):
    pdf = small_run / "results" / "report" / "report.pdf"
    pages = len(PdfReader(pdf).pages)
    subprocess.run([PDFTOPPM, "-r", "40", "-png", str(pdf), str(tmp_path / "page")],
                   check=True, timeout=120)
    images = sorted(tmp_path.glob("page-*.png"))
    assert len(images) == pages >= 4
    assert all(image.stat().st_size > 2000 for image in images)  # not blank


PDFTOTEXT = shutil.which("pdftotext")


def _text_area() -> tuple[float, float]:
    """The page's left and right margins [pt] from report/style.css's @page rule."""
    from test_workflow import ROOT

    css = (ROOT / "report" / "style.css").read_text()
    page = css.split("@page", 1)[1]
    top, right, bottom, left = (float(value) * 72 / 25.4 for value in re.search(
        r"margin:\s*([\d.]+)mm\s+([\d.]+)mm\s+([\d.]+)mm\s+([\d.]+)mm", page).groups())
    return left, right


@needs(PDFTOTEXT is not None, "pdftotext (Debian's poppler-utils)")
def test_no_word_of_the_pdf_lies_outside_the_text_area(small_run, tmp_path):
    """Every word's box (pdftotext -bbox) lies between the page's left and right margins
    (1 pt of slack): no table or caption runs off the page."""
    boxes = tmp_path / "boxes.html"
    subprocess.run([PDFTOTEXT, "-bbox", str(small_run / "results" / "report" / "report.pdf"),
                    str(boxes)], check=True, timeout=120)
    left, right = _text_area()
    outside = []
    for number, (width, body) in enumerate(re.findall(
            r'<page width="([\d.]+)" height="[\d.]+">(.*?)</page>', boxes.read_text(), re.S),
            start=1):
        for x_min, x_max, word in re.findall(
                r'<word xMin="([\d.]+)" yMin="[\d.]+" xMax="([\d.]+)" yMax="[\d.]+">(.*?)</word>',
                body):
            if float(x_min) < left - 1 or float(x_max) > float(width) - right + 1:
                outside.append((number, word, float(x_max)))
    assert outside == [], f"{len(outside)} words off the text area, first: {outside[:5]}"


# Appended to a copy of the report: after load, list every table wider than its container.
WIDTH_PROBE = """<script>
window.addEventListener("load", () => {
  const wide = Array.from(document.querySelectorAll("table")).filter(
    table => table.scrollWidth > table.parentElement.clientWidth + 1);
  document.body.setAttribute("data-wide", wide.length + ":" + wide.map(
    table => (table.caption ? table.caption.textContent : table.rows[0].textContent)
      .slice(0, 60)).join("|"));
});
</script>"""


@needs(CHROMIUM is not None, "Debian's chromium (package chromium)")
def test_no_html_table_is_wider_than_its_container_at_a4_width(small_run, tmp_path):
    """In headless Chromium at the width of an A4 page (794 px at 96 dpi)."""
    html = (small_run / "results" / "report" / "report.html").read_text()
    page = tmp_path / "report.html"
    page.write_text(html.replace("</body>", WIDTH_PROBE + "</body>"))
    process = _dump_dom(page, tmp_path, "--window-size=794,1123")
    match = re.search(r'data-wide="(\d+):([^"]*)"', process.stdout)
    assert match, process.stderr[-2000:]
    assert match.group(1) == "0", match.group(2)


@needs(PDFTOTEXT is not None, "pdftotext (Debian's poppler-utils)")
def test_the_pdf_opens_with_the_summary_and_its_contents_give_the_right_pages(small_run):
    """Page 1 is the summary (the results-in-brief table and the paper's Fig. 2, its axes'
    labels and its note); each line of the contents names a section and the page its heading is
    on; figures and tables are numbered 1, 2, 3, …"""
    pdf = str(small_run / "results" / "report" / "report.pdf")
    pages = subprocess.run([PDFTOTEXT, "-layout", pdf, "-"], check=True, capture_output=True,
                           text=True, timeout=120).stdout.split("\f")
    assert "Summary" in pages[0] and "Table 1. Results in brief" in pages[0]
    # the whole table on page 1: a verdict ends a line there for every claim
    claims = pd.read_csv(small_run / "results" / "report" / "data" / "claims.csv")
    verdicts = re.findall(r"\b(agree|disagree|undetermined)\s*$", pages[0], re.M)
    assert len(verdicts) == len(claims) >= 5
    assert "imperfection length L_s [m]" in pages[0] and "Fig. 2 reproduced" in pages[0]
    text = "\f".join(pages)
    entries = re.findall(r"^(\d+)\. ([^.\n]+?) \.{3,} (\d+)$", text, re.M)
    assert len(entries) >= 10
    for number, title, page in entries:
        heading = re.compile(rf"^\s*{number}\. {re.escape(title.strip())}\s*$", re.M)
        assert heading.search(pages[int(page) - 1]), (number, title, page)
    assert [int(number) for number, _, _ in entries] == list(range(1, len(entries) + 1))
    for kind in ("Figure", "Table"):
        numbers = [int(n) for n in re.findall(rf"^\s*{kind} (\d+)\. ", text, re.M)]
        assert numbers == list(range(1, len(numbers) + 1)) and len(numbers) >= 3, kind


def test_every_text_of_the_pdf_is_legible_at_a4(small_run):
    """Each run of text in the PDF, the figures' own labels, ticks and legends included (their
    SVG text stays text), is set at 5.5 pt or more once scaled onto the A4 page: the font size
    times the scale of its text and transformation matrices (measured: body 9–10.5 pt, the
    smallest the figures' legends at 5.6 pt).  A figure drawn too wide, scaled down to the text
    width, fails it."""
    sizes = []
    for number, page in enumerate(PdfReader(small_run / "results" / "report" / "report.pdf")
                                  .pages, start=1):
        def visit(text, cm, tm, font, size, number=number):
            if text.strip():
                a, b = tm[0] * cm[0] + tm[1] * cm[2], tm[0] * cm[1] + tm[1] * cm[3]
                c, d = tm[2] * cm[0] + tm[3] * cm[2], tm[2] * cm[1] + tm[3] * cm[3]
                sizes.append((size * abs(a * d - b * c) ** 0.5, number, text.strip()[:40]))
        page.extract_text(visitor_text=visit)
    assert len(sizes) > 500
    small = sorted(entry for entry in sizes if entry[0] < 5.5)
    assert small == [], f"{len(small)} runs of text under 5.5 pt, first: {small[:5]}"
