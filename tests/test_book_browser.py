"""The built book in a real browser (``make browser-test``, after ``make book-test``): headless Chromium,
with the network switched off, opens every page and checks what a reader would see.

Per page: no JavaScript console errors; every ``<img>`` and ``<video>`` loads and decodes; every formula
is typeset by MathJax (served from the book itself) and no raw TeX is left; every internal link points
to a file of the build; every table and figure fits the page's content column (:func:`too_wide`). The
search page finds "alpha". A screenshot of every page is saved under ``<build>/screenshots/`` for
inspection.
"""

import os
import shutil
from pathlib import Path
from urllib.parse import unquote, urldefrag, urlparse

import pytest
from test_notebooks import NOT_YET_THIN

pytestmark = pytest.mark.book_html

HTML = os.environ.get("MEDAEXTRA_BOOK_HTML")
INSTALL = ("apt-get install -y chromium chromium-driver, then pip install -r requirements-browser.txt "
           "(`make browser-test` does both)")


@pytest.fixture(scope="module")
def html_root():
    if not HTML:
        pytest.skip("MEDAEXTRA_BOOK_HTML is not set (run `make browser-test` after `make book-test`)")
    path = Path(HTML).resolve()
    assert (path / "index.html").is_file(), f"{path}: no built book here"
    return path


@pytest.fixture(scope="module")
def browser():
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        pytest.fail(f"selenium is not installed: {INSTALL}")
    binary, driver_path = shutil.which("chromium"), shutil.which("chromedriver")
    if not binary or not driver_path:
        pytest.fail(f"no Chromium browser or driver on this machine: {INSTALL}")
    opts = webdriver.ChromeOptions()
    opts.binary_location = binary
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1280,1600", "--allow-file-access-from-files"):
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(driver_path), options=opts)
    driver.execute_cdp_cmd("Network.enable", {})
    driver.execute_cdp_cmd("Network.emulateNetworkConditions", {  # no network at all: the book must not need one
        "offline": True, "latency": 0, "downloadThroughput": 0, "uploadThroughput": 0})
    yield driver
    driver.quit()


def pages(root: Path) -> list[Path]:
    """Every page but the index, the search page and redirect stubs (the root index.html points to the
    first chapter, which is checked itself)."""
    skip = {"genindex.html", "search.html"}
    return sorted(p for p in root.rglob("*.html") if p.name not in skip and "_static" not in p.parts
                  and "_sources" not in p.parts and 'http-equiv="refresh"' not in p.read_text(errors="replace")[:2000].lower())


def _wait(driver, script: str, seconds: float = 20.0):
    from selenium.webdriver.support.ui import WebDriverWait

    return WebDriverWait(driver, seconds, poll_frequency=0.2).until(lambda d: d.execute_script(script))


TYPESET = """
const math = document.querySelectorAll('.math, span.math, div.math');
if (!window.MathJax || !MathJax.startup || !MathJax.startup.promise) return math.length === 0 ? 'none' : false;
if (!window.__typeset) { window.__typeset = 'pending'; MathJax.startup.promise.then(() => { window.__typeset = 'done'; }); }
return window.__typeset === 'done' ? 'done' : false;
"""

LOADED = "return document.readyState === 'complete' && Array.from(document.images).every(i => i.complete);"

CHECK = r"""
const bad = [];
for (const img of document.images) {
  if (!img.complete || img.naturalWidth === 0) bad.push('image does not load: ' + img.getAttribute('src'));
}
for (const v of document.querySelectorAll('video')) {
  if (v.readyState < 1 || v.videoWidth === 0) bad.push('video does not load: ' + (v.currentSrc || v.getAttribute('src')));
}
const math = Array.from(document.querySelectorAll('.math'));
const typeset = document.querySelectorAll('mjx-container').length;
for (const m of math) {
  if (!m.querySelector('mjx-container') && !m.closest('mjx-container')) {
    bad.push('formula not typeset: ' + m.textContent.slice(0, 60));
  }
}
const root = document.querySelector('main, article, body');
const text = root ? root.innerText : '';
const raw = text.match(/\$[^$\n]{1,80}\$|\\\([^\n]{1,80}?\\\)|\\\[[^\n]{1,80}?\\\]/);
if (raw) bad.push('raw TeX left in the page: ' + raw[0]);
return {bad: bad, math: math.length, typeset: typeset,
        links: Array.from(document.querySelectorAll('a[href]')).map(a => a.getAttribute('href'))};
"""


COLUMN: str = "article.bd-article"
"""The page's content column in the book's theme (sphinx-book-theme): the article between the sidebars."""
MIN_FIGURE_SCALE: float = 0.75
"""The smallest share of its drawn width a figure may be shown at. The book's figures are PNGs at 100 dpi:
shown at 0.75 of that, 10-pt text (13.9 px as drawn) still reads at 10.4 px. The house width of a
full-column figure, 8.5 in, shows at 0.77 in the 676-px column of a 1280-px window; a figure drawn wider
is shrunk until its labels are too small to read."""

FIT = r"""
const [selector, minScale] = arguments;
const col = document.querySelector(selector);
if (!col) return ['no content column ' + selector + ' on the page'];
const box = col.getBoundingClientRect(), cs = getComputedStyle(col);
const left = box.left + parseFloat(cs.paddingLeft) + parseFloat(cs.borderLeftWidth);
const right = box.right - parseFloat(cs.paddingRight) - parseFloat(cs.borderRightWidth);
const width = right - left, bad = [], px = v => Math.round(v) + ' px';
const name = el => {
  const fig = el.closest('figure[id], div.figure[id]');
  if (fig) return fig.id;
  const head = (el.tagName === 'TABLE' ? el.innerText : (el.getAttribute('src') || '')).trim();
  return '"' + head.replace(/\s+/g, ' ').slice(0, 50) + '"';
};
for (const el of col.querySelectorAll('img, video, table')) {
  const r = el.getBoundingClientRect();
  if (r.width < 1 || r.height < 1) continue;  // not shown (a collapsed cell)
  const kind = el.tagName === 'TABLE' ? 'table' : 'figure';
  const needs = el.tagName === 'TABLE' ? Math.max(el.scrollWidth, r.width) : r.width;
  if (needs > width + 1 || r.left < left - 1 || r.left + needs > right + 1) {
    bad.push(kind + ' ' + name(el) + ' is ' + px(needs) + ' wide in a ' + px(width) + ' column');
  } else if (el.tagName === 'IMG' && el.naturalWidth && r.width < minScale * el.naturalWidth - 1) {
    bad.push('figure ' + name(el) + ' is drawn ' + px(el.naturalWidth) + ' wide and shown at ' +
             Math.round(100 * r.width / el.naturalWidth) + ' % to fit the ' + px(width) + ' column');
  }
}
return bad;
"""


def too_wide(driver, column: str = COLUMN, min_scale: float = MIN_FIGURE_SCALE) -> list[str]:
    """Every table and figure of the open page that does not fit its content column, one line each.

    What a reader sees decides:

    * a table fits when its full width (its ``scrollWidth``) fits the column. The theme puts a wide
      table in a horizontally scrolling box, but that box hides the table's right part behind a
      scrollbar that overlay-scrollbar systems (macOS, phones) do not show and that sits below a tall
      table, so a reader sees a table cut off: too wide, scrolling or not;
    * a figure (``<img>``, ``<video>``) fits when its box lies inside the column and an image is shown
      at no less than ``min_scale`` of its drawn width (:data:`MIN_FIGURE_SCALE`): the theme shrinks an
      image to the column (``max-width: 100%``), so a figure drawn too wide never overflows, but its
      text shrinks with it.

    Elements not shown (zero size) are skipped. Each line names the figure (its ``id``) or the table
    (its first words) and the widths, in CSS pixels.
    """
    return driver.execute_script(FIT, column, min_scale)


def _internal_target(page: Path, href: str) -> Path | None:
    """The file an internal link points to (None for an external link or an anchor on the same page)."""
    url, _ = urldefrag(href)
    parsed = urlparse(url)
    if not url or parsed.scheme or parsed.netloc:
        return None
    return (page.parent / unquote(parsed.path)).resolve()


def test_the_network_is_off(browser):
    browser.get("about:blank")
    error = browser.execute_async_script(
        "const done = arguments[arguments.length - 1];"
        "fetch('https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-chtml.js').then(() => done(null), e => done(String(e)));")
    browser.get_log("browser")  # drain: the refused fetch is logged as a console error, not a page's
    assert error, "the browser reached the network: the offline checks below would prove nothing"


def test_every_page_reads_offline_in_a_real_browser(html_root, browser):
    shots = html_root.parent / "screenshots"
    shots.mkdir(exist_ok=True)
    problems, typeset_pages = [], 0
    for path in pages(html_root):
        name = path.relative_to(html_root).as_posix()
        browser.get(path.as_uri())
        try:
            state = _wait(browser, TYPESET)
        except Exception:
            state = "timeout"
            problems.append(f"{name}: MathJax did not finish typesetting")
        result = browser.execute_script(CHECK)
        here = Path(unquote(urlparse(browser.current_url).path))  # after a redirect (the root index.html)
        problems += [f"{name}: {b}" for b in result["bad"]]
        if result["math"] and not result["typeset"]:
            problems.append(f"{name}: {result['math']} formulas and no MathJax output")
        typeset_pages += bool(result["typeset"]) and state == "done"
        for href in result["links"]:
            target = _internal_target(here, href)
            if target is not None and not (target.is_file() or (target / "index.html").is_file()):
                problems.append(f"{name}: broken internal link {href}")
        for entry in browser.get_log("browser"):
            if entry["level"] == "SEVERE":
                problems.append(f"{name}: console error: {entry['message'][:200]}")
        browser.save_screenshot(str(shots / (name.replace("/", "__").removesuffix(".html") + ".png")))
    assert not problems, "\n".join(problems)
    assert typeset_pages >= 3, f"only {typeset_pages} pages with typeset math"


def test_search_finds_alpha_offline(html_root, browser):
    browser.get((html_root / "search.html").as_uri() + "?q=alpha")
    found = _wait(browser, "const r = document.querySelectorAll('#search-results li, ul.search li');"
                           "return r.length > 0 ? r.length : false;", 30)
    assert found > 0
    assert not [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]


def test_tables_and_figures_fit_the_column(html_root, browser):
    """Every chapter's tables and figures fit the content column (:func:`too_wide`), except where
    ``NOT_YET_THIN`` (tests/test_notebooks.py) still excuses a chapter; an excuse that is no longer needed
    fails too, so that the list only shrinks."""
    problems = []
    for path in pages(html_root):
        name = path.relative_to(html_root).as_posix()
        browser.get(path.as_uri())
        try:  # measured as a reader sees the page: typeset (formulas change widths) and every image decoded
            _wait(browser, TYPESET)
            _wait(browser, LOADED)
        except Exception:
            problems.append(f"{name}: the page did not finish loading and typesetting")
        wide = too_wide(browser)
        excused = "fits_column" in NOT_YET_THIN.get(f"{path.stem}.ipynb", {})
        if excused and not wide:
            problems.append(f"{name}: fits the column now: remove 'fits_column' from NOT_YET_THIN['{path.stem}.ipynb']")
        elif not excused:
            problems += [f"{name}: {w}" for w in wide]
    assert not problems, "\n".join(problems)


SYNTHETIC = """<!doctype html><html><head><style>
body {{ margin: 0; width: 1000px; }} article {{ width: 600px; padding: 0 20px; }} img {{ max-width: 100%; }}
figure {{ margin: 0; }} td {{ padding: 0 4px; white-space: nowrap; }} .scroll {{ overflow-x: auto; }} .clip {{ overflow: hidden; }}
</style></head><body><article class="bd-article">
<table><tr><td>narrow</td><td>1.0</td></tr></table>
<div class="scroll"><table id="t"><tr>{cells}</tr></table></div>
<div class="clip"><table><tr><td>cut off</td>{cells}</tr></table></div>
<figure id="fig-fits"><img src="{small}"></figure>
<figure id="fig-shrunk"><img src="{large}"></figure>
<figure id="fig-overflows"><img src="{large}" style="max-width: none"></figure>
<figure id="fig-hidden" style="display: none"><img src="{large}"></figure>
</article></body></html>"""


def _png(width: int, height: int = 20) -> str:
    """A blank PNG of the given size, as a data URL."""
    import base64
    import struct
    import zlib

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    raw = b"".join(b"\0" + b"\xff" * width for _ in range(height))
    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0))
           + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
    return "data:image/png;base64," + base64.b64encode(png).decode()


def test_too_wide_finds_what_does_not_fit_on_a_synthetic_page(tmp_path, browser):
    """:func:`too_wide` on a page of known widths: a 600-px column with a narrow table, a wide table in a
    scrolling box and one in a clipping box, an image that fits, one shrunk to half its drawn width, one
    that overflows, and one not shown."""
    page = tmp_path / "page.html"
    page.write_text(SYNTHETIC.format(cells="<td>a wide column of text</td>" * 12, small=_png(500), large=_png(1200)))
    browser.get(page.as_uri())
    found = too_wide(browser)
    assert len(found) == 4, found
    scrolling, clipped, shrunk, overflowing = found
    assert scrolling.startswith('table "a wide column') and scrolling.endswith("wide in a 600 px column")
    assert clipped.startswith('table "cut off')
    assert shrunk == "figure fig-shrunk is drawn 1200 px wide and shown at 50 % to fit the 600 px column"
    assert overflowing == "figure fig-overflows is 1200 px wide in a 600 px column"
    assert too_wide(browser, min_scale=0.4) == [scrolling, clipped, overflowing]
    assert too_wide(browser, column="main") == ["no content column main on the page"]
