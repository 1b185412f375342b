"""The built book in a real browser (``make browser-test``, after ``make book-test``): headless Chromium,
with the network switched off, opens every page and checks what a reader would see.

Per page: no JavaScript console errors; every ``<img>`` and ``<video>`` loads and decodes; every formula
is typeset by MathJax (served from the book itself) and no raw TeX is left; every internal link points
to a file of the build. The search page finds "alpha". A screenshot of every page is saved under
``<build>/screenshots/`` for inspection.
"""

import os
import shutil
from pathlib import Path
from urllib.parse import unquote, urldefrag, urlparse

import pytest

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
