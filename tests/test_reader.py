"""Read the report as a reader would: the HTML in headless Chromium, the PDF as page images.

Chromium (Debian's `chromium`) and pdftoppm (`poppler-utils`) are installed by .ci/run; where a
machine lacks them these tests skip and say why, and under CI they fail (real_parts.needs)."""

import re
import shutil
import subprocess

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


@needs(CHROMIUM is not None, "Debian's chromium (package chromium)")
def test_every_figure_loads_in_headless_chromium(small_run, tmp_path):
    html = (small_run / "results" / "report" / "report.html").read_text()
    page = tmp_path / "report.html"
    page.write_text(html.replace("</body>", PROBE + "</body>"))
    profile = tmp_path / "profile"
    process = subprocess.run(
        [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
         "--no-first-run", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", f"--user-data-dir={profile}", "--virtual-time-budget=15000",
         "--dump-dom", page.as_uri()],
        capture_output=True, text=True, timeout=120)
    match = re.search(r'data-images="(\d+)/(\d+)"', process.stdout)
    assert match, process.stderr[-2000:]
    total, loaded = map(int, match.groups())
    assert total == html.count("<img ") >= 8
    assert loaded == total


@needs(PDFTOPPM is not None, "pdftoppm (Debian's poppler-utils)")
def test_pdf_pages_render_to_images(small_run, tmp_path):
    pdf = small_run / "results" / "report" / "report.pdf"
    pages = len(PdfReader(pdf).pages)
    subprocess.run([PDFTOPPM, "-r", "40", "-png", str(pdf), str(tmp_path / "page")],
                   check=True, timeout=120)
    images = sorted(tmp_path.glob("page-*.png"))
    assert len(images) == pages >= 4
    assert all(image.stat().st_size > 2000 for image in images)  # not blank
