"""``legval report`` opened in headless Chromium at 1400×900, as a reader sees it.

The quick report (every section on its quick defaults, ~4 min on 2 cores; marked slow) is checked
for: the headline numbers equal what results.json holds; no sideways scroll at 1400 px; every image
captioned in words; no table wider than 12 columns; no literal Markdown; no absolute path; the
page weight (folder ≤ 10 MB, images ≤ 1.5 MB on first load). Screenshots of the top of the page and
of one figure are kept in test-artifacts/. ``LEGVAL_REPORT_DIR`` points the tests at an existing
quick report folder instead of writing one.

The browser is driven through chromedriver's W3C WebDriver HTTP API with the standard library
(no selenium). The tests skip, saying why, only when chromium or chromedriver is not installed
(``.ci/run`` installs the Debian packages ``chromium`` and ``chromium-driver`` where missing).
"""

from __future__ import annotations

import base64
import json
import math
import os
import re
import shutil
import socket
import subprocess
import tempfile
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from legval.experiments import commands as cli
from legval.experiments.common.equations import errata_counts
from legval.experiments.page.headline import lookup
from legval.experiments.page.render import SectionStatus
from legval.experiments.report import SECTIONS, SectionResult, render_html

ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts"
WIDTH, HEIGHT = 1400, 900
CHROME_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
               "--disable-background-networking", "--disable-component-update", "--disable-sync",
               "--hide-scrollbars", f"--window-size={WIDTH},{HEIGHT}"]
#: the weight targets: the quick report folder, and the images a reader's browser loads at once
FOLDER_MB, FIRST_LOAD_MB = 10.0, 1.5

#: makes every <img> load (they are lazy), waits for every <img> and <video> to load or fail,
#: then reports what each resolved to
_MEDIA_JS = """
const done = arguments[0];
const imgs = [...document.images], vids = [...document.querySelectorAll('video')];
imgs.forEach(i => { i.loading = 'eager'; });
const wait = (el, ok, ev) => new Promise(r => { if (ok(el)) r(); else {
    el.addEventListener(ev, r, {once: true}); el.addEventListener('error', r, {once: true}); } });
Promise.all([...imgs.map(i => wait(i, x => x.complete, 'load')),
             ...vids.map(v => wait(v, x => x.readyState >= 1 || x.error, 'loadedmetadata'))]).then(() =>
  done({imgs: imgs.map(i => ({src: i.getAttribute('src'), w: i.naturalWidth, h: i.naturalHeight})),
        vids: vids.map(v => ({src: v.getAttribute('src'), w: v.videoWidth, h: v.videoHeight,
                              error: v.error && v.error.code, duration: v.duration,
                              preload: v.getAttribute('preload')})),
        links: [...document.querySelectorAll('a[href]')].map(a => a.getAttribute('href')),
        text: document.body.innerText.length,
        height: document.documentElement.scrollHeight}));
"""

#: what the page shows, read before anything is scrolled or forced to load
_PAGE_JS = """
const q = s => [...document.querySelectorAll(s)];
return {
  width: document.documentElement.scrollWidth, inner: window.innerWidth,
  loaded: q('img').filter(i => i.complete && i.naturalWidth > 0).map(i => i.getAttribute('src')),
  lazy: q('img').map(i => i.getAttribute('loading')),
  figures: q('td.num[data-source]').map(e => ({text: e.innerText, sources: e.dataset.source,
                                               scale: e.dataset.scale, int: e.dataset.int || null,
                                               bottom: e.getBoundingClientRect().bottom})),
  counts: q('[data-count]').map(e => ({text: e.innerText, verdict: e.dataset.count,
                                       source: e.dataset.source})),
  errata: q('[data-errata]').map(e => ({text: e.innerText, key: e.dataset.errata})),
  equations: q('[data-equations]').map(e => ({text: e.innerText, key: e.dataset.equations})),
  headline_bottom: document.getElementById('headline').getBoundingClientRect().bottom,
  tables: q('table').map(t => ({cols: Math.max(0, ...[...t.rows].map(r => [...r.cells].reduce(
            (n, c) => n + c.colSpan, 0))), right: t.getBoundingClientRect().right})),
  images: q('img').map(i => { const f = i.closest('figure'); const c = f && f.querySelector('figcaption');
            return {src: i.getAttribute('src'), caption: c ? c.innerText : ''}; }),
  text: document.body.innerText,
  nav: q('nav a').map(a => a.getAttribute('href')),
  navPosition: getComputedStyle(document.querySelector('nav')).position,
};
"""


class ChromedriverError(RuntimeError):
    """An error answer of chromedriver, with the message it sent."""


class Browser:
    """A headless Chromium session behind chromedriver (W3C WebDriver over HTTP)."""

    def __init__(self) -> None:
        self._start()

    def _start(self) -> None:
        """Start chromedriver and a Chromium session on a fresh profile."""
        self.sid = None
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            self.port = s.getsockname()[1]
        self.driver = subprocess.Popen(["chromedriver", f"--port={self.port}"],
                                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        self.profile = tempfile.mkdtemp(prefix="legval-chromium-")  # a fresh --user-data-dir
        deadline = time.monotonic() + 30
        while True:
            try:
                self._call("GET", "/status")
                break
            except OSError:
                if time.monotonic() > deadline or self.driver.poll() is not None:
                    self.close()
                    raise RuntimeError("chromedriver did not start within 30 s") from None
                time.sleep(0.1)
        caps = {"browserName": "chrome", "goog:chromeOptions": {
            "binary": shutil.which("chromium"), "args": [*CHROME_ARGS, f"--user-data-dir={self.profile}"]}}
        self.sid = self._call("POST", "/session", {"capabilities": {"alwaysMatch": caps}})["sessionId"]
        self.page: Path | None = None  # the page last loaded

    def _call(self, method: str, path: str, body: dict | None = None):
        req = urllib.request.Request(f"http://127.0.0.1:{self.port}{path}", method=method,
                                     data=None if body is None else json.dumps(body).encode(),
                                     headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=60) as r:
                return json.loads(r.read())["value"]
        except urllib.error.HTTPError as exc:  # chromedriver's own words, not only "500"
            raise ChromedriverError(f"{method} {path}: HTTP {exc.code}: {exc.read()[:600]!r}") from exc

    def open(self, path: Path) -> dict:
        """Load a local page, wait for its media; return what every <img>/<video>/<a> resolved to."""
        self._call("POST", f"/session/{self.sid}/url", {"url": path.resolve().as_uri()})
        self._call("POST", f"/session/{self.sid}/timeouts", {"script": 60_000})
        return self._call("POST", f"/session/{self.sid}/execute/async", {"script": _MEDIA_JS, "args": []})

    def load(self, path: Path) -> None:
        """Load a local page (nothing forced to load)."""
        self._call("POST", f"/session/{self.sid}/url", {"url": path.resolve().as_uri()})
        self.page = path

    def run(self, script: str) -> dict:
        return self._call("POST", f"/session/{self.sid}/execute/sync", {"script": script, "args": []})

    def screenshot(self) -> bytes:
        """PNG of what the window shows."""
        return base64.b64decode(self._call("GET", f"/session/{self.sid}/screenshot"))

    def screenshot_of(self, css: str) -> bytes:
        """PNG of the first element matching ``css``, scrolled into view.

        Chromium 156 on the 2-core machine sometimes stops answering an element screenshot
        ("Timed out receiving message from renderer: 10.000"), and may stay so for the page or for
        the whole browser (in a CI run the reloaded page timed out twice more): then the page is
        loaded again, next in a new browser (a fresh chromedriver, Chromium and profile), and the
        screenshot retaken, up to four times in all. What the screenshot must show is checked by
        the tests, not here.
        """
        for attempt in range(4):
            try:
                return self._element_png(css)
            except ChromedriverError as exc:
                page = self.page
                if attempt == 3 or "timeout" not in str(exc) or page is None:
                    raise
                if attempt >= 1:
                    try:
                        self.close()
                    except (ChromedriverError, OSError):  # the stuck session may not close cleanly
                        pass
                    self._start()
                self.load(page)
                time.sleep(1.0)
        raise AssertionError("unreachable")

    def _element_png(self, css: str) -> bytes:
        el = self._call("POST", f"/session/{self.sid}/element", {"using": "css selector", "value": css})
        eid = next(iter(el.values()))
        sel = json.dumps(css)
        self.run(f"const f = document.querySelector({sel}); f.scrollIntoView(); "
                 "f.querySelectorAll('img').forEach(i => { i.loading = 'eager'; });")
        deadline = time.monotonic() + 30
        while not self.run(f"return [...document.querySelector({sel}).querySelectorAll('img')]"
                           ".every(i => i.complete && i.naturalWidth > 0)") and time.monotonic() < deadline:
            time.sleep(0.2)
        time.sleep(0.3)
        return base64.b64decode(self._call("GET", f"/session/{self.sid}/element/{eid}/screenshot"))

    def close(self) -> None:
        try:
            if getattr(self, "sid", None):
                self._call("DELETE", f"/session/{self.sid}")
        finally:
            self.driver.terminate()
            self.driver.wait(timeout=30)
            shutil.rmtree(self.profile, ignore_errors=True)


@pytest.fixture(scope="module")
def browser() -> Iterator[Browser]:
    missing = [b for b in ("chromium", "chromedriver") if shutil.which(b) is None]
    if missing:
        pytest.skip(f"{' and '.join(missing)} not installed: the report's browser test needs the Debian "
                    "packages chromium and chromium-driver (.ci/run installs them)")
    b = Browser()
    yield b
    b.close()


@pytest.fixture(scope="module")
def quick_report(tmp_path_factory) -> Path:
    """The quick report: ``legval report`` on its defaults (or the folder LEGVAL_REPORT_DIR names)."""
    given = os.environ.get("LEGVAL_REPORT_DIR")
    if given:
        return Path(given)
    out = tmp_path_factory.mktemp("report")
    code = cli.main(["report", "--out", str(out), "--quiet"])
    assert code == 0, f"legval report exited {code}"
    return out


@pytest.fixture(scope="module")
def page(browser, quick_report) -> dict:
    """What the top of the quick report shows at 1400×900 before any scrolling; screenshots."""
    browser.load(quick_report / "index.html")
    time.sleep(1.0)  # the images in view load
    seen = browser.run(_PAGE_JS)
    ARTIFACTS.mkdir(exist_ok=True)
    (ARTIFACTS / "report-top.png").write_bytes(browser.screenshot())
    (ARTIFACTS / "report-figure.png").write_bytes(browser.screenshot_of("#friction figure.fig"))
    return seen


def _png_stats(png: bytes) -> tuple[float, float]:
    """(pixel std, fraction of non-white pixels) of a PNG."""
    import io

    from PIL import Image

    a = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), float)
    return float(a.std()), float((a.min(axis=-1) < 240).mean())


def _check_page(page: Path, seen: dict, out: Path) -> None:
    root = page.parent
    for img in seen["imgs"]:
        assert img["w"] > 0 and img["h"] > 0, f"<img src={img['src']}> did not load in Chromium"
    for vid in seen["vids"]:
        assert vid["error"] is None and vid["w"] > 0, \
            f"<video src={vid['src']}> did not decode in Chromium (error {vid['error']}, width {vid['w']})"
    for href in seen["links"]:
        if not href.startswith(("#", "http:", "https:")):
            assert (root / href).is_file(), f"link {href} points to no file"
    # every PNG and MP4 a section wrote is on the page (the report drops nothing)
    shown = {i["src"] for i in seen["imgs"]} | {v["src"] for v in seen["vids"]}
    written = {str(p.relative_to(out)) for p in out.rglob("*") if p.suffix in (".png", ".mp4")}
    assert written <= shown, f"written but not on the page: {sorted(written - shown)}"


def _numbers(text: str) -> list[float]:
    """The numbers a cell shows ('1.43e−13', '−0.72 … 0.217 ms', '240/240')."""
    t = text.replace("−", "-")
    return [float(v) for v in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", t)]


@pytest.mark.slow
def test_headline_numbers_equal_results_json(page, quick_report):
    """Every number of the headline panel is the one results.json holds (to the 3 significant
    figures shown), and the panel is on the first screen at 1400×900."""
    res = json.loads((quick_report / "results.json").read_text())
    data = {f: v for s in res["sections"] for f, v in s["data"].items()}
    assert len(page["figures"]) >= 10, f"only {len(page['figures'])} key figures in the headline"
    for f in page["figures"]:
        shown = _numbers(f["text"])
        values = [lookup(data, src) for src in f["sources"].split()]
        if f["int"]:
            assert shown[0] == float(values[0]), (f, values)
            continue
        for got, want in zip(shown, values, strict=False):
            want = float(want) * float(f["scale"])
            # shown to 3 significant figures: within half a unit of the third digit
            assert math.isclose(got, want, rel_tol=5e-3, abs_tol=1e-300), (f, want)
    for c in page["counts"]:
        file = c["source"].split("#")[0]
        want = sum(x["verdict"] == c["verdict"] for x in data[file]["claims"])
        assert int(c["text"]) == want, (c, want)
    assert {c["verdict"] for c in page["counts"]} >= {"confirmed", "contradicted", "qualified"}
    errata = errata_counts(res["docs"]["errata.md"])
    assert len(page["errata"]) >= 4
    for e in page["errata"]:
        key, kind = e["key"].split(":")
        assert int(e["text"]) == errata[key][kind], (e, errata[key])
    assert len(page["equations"]) == 8
    for e in page["equations"]:
        key, status = e["key"].split(":")
        assert int(e["text"]) == res["equations"][key][status], e
    # the whole panel within the first screen (the window is 900 px high)
    assert page["headline_bottom"] <= HEIGHT, f"the headline ends at {page['headline_bottom']:.0f} px"


@pytest.mark.slow
def test_no_sideways_scroll_and_no_table_wider_than_12_columns(page):
    assert page["width"] <= page["inner"] == WIDTH, f"the page is {page['width']} px wide at {WIDTH} px"
    wide = [t for t in page["tables"] if t["cols"] > 12 or t["right"] > WIDTH]
    assert not wide, f"tables wider than 12 columns or the window: {wide[:3]}"


@pytest.mark.slow
def test_every_image_has_a_caption_in_words(page):
    assert len(page["images"]) >= 15, f"only {len(page['images'])} images"
    for img in page["images"]:
        cap = img["caption"]
        name = img["src"].rsplit("/", 1)[-1]
        assert len(cap.split()) >= 12, f"{img['src']}: caption {cap!r} is not a description"
        assert name not in cap and not re.fullmatch(r"\S+\.(png|svg)", cap), f"{img['src']}: {cap!r}"


@pytest.mark.slow
def test_no_literal_markdown_and_no_absolute_path(page, quick_report):
    text = page["text"]
    for mark in ("**", "`", "\\|", "](", "\n- ", "\n* ", "\n#"):
        at = text.find(mark)
        assert at < 0, f"literal Markdown {mark!r} on the page: …{text[max(at - 60, 0):at + 60]}…"
    emph = re.findall(r"(?<![\w)])\*[A-Za-z][A-Za-z ]*\*(?![\w(])", text)
    assert not emph, f"literal *emphasis* on the page: {emph[:3]}"
    source = (quick_report / "index.html").read_text()
    absolute = re.findall(r"(?<![\w.:/])/(?:tmp|home|work|root|usr|opt|var)/[^\s'\"<]*", source)
    assert str(quick_report.resolve()) not in source and not absolute, f"absolute paths: {absolute[:3]}"
    assert "file:" not in source


@pytest.mark.slow
def test_sticky_contents_names_every_part(page):
    assert page["navPosition"] in ("fixed", "sticky")
    want = {"#headline", "#errata", "#equations", "#contact-model", "#provenance", "results.json"}
    want |= {f"#{sid}" for sid, _, _ in SECTIONS}
    assert want <= set(page["nav"]), sorted(want - set(page["nav"]))


@pytest.mark.slow
def test_page_weight(page, quick_report):
    folder = sum(p.stat().st_size for p in quick_report.rglob("*") if p.is_file()) / 1e6
    assert folder <= FOLDER_MB, f"the quick report folder is {folder:.1f} MB"
    first = sum((quick_report / src).stat().st_size for src in page["loaded"]) / 1e6
    assert first <= FIRST_LOAD_MB, f"{first:.2f} MB of images load at once: {page['loaded']}"
    assert all(v == "lazy" for v in page["lazy"]), "every image is lazy-loaded"


@pytest.mark.slow
def test_quick_report_media_resolve_in_chromium(browser, page, quick_report):
    """Every image and video resolves (videos fetch only their metadata up front); the screenshots
    are not blank."""
    index = quick_report / "index.html"
    seen = browser.open(index)
    _check_page(index, seen, quick_report)
    assert seen["vids"] and all(v["preload"] == "metadata" for v in seen["vids"]), seen["vids"]
    for name in ("report-top.png", "report-figure.png"):
        std, inked = _png_stats((ARTIFACTS / name).read_bytes())
        # a rendered page has text and lines: std > 5 and ink on > 2 % of the pixels (blank: 0, 0)
        assert std > 5 and inked > 0.02, f"{name} looks blank: std {std:.1f}, ink {inked:.3%}"


@pytest.mark.slow
def test_the_servo_tables_say_which_runner_made_each_row(quick_report):
    """The standing and walking sections' six tables each end in a runner column, one cell per
    line, equal to the runner of the CSV row it shows (these tables show every CSV row), and the
    caption says what the value means."""
    import csv
    from html.parser import HTMLParser

    class Tables(HTMLParser):
        def __init__(self) -> None:
            super().__init__()
            self.found: dict[str, dict] = {}
            self.link = self.cell = None
            self.caption = ""

        def handle_starttag(self, tag, attrs):
            a = dict(attrs)
            if tag == "a" and self.cell == "caption" and a.get("href", "").endswith(".csv"):
                self.link = a["href"]  # a table's caption links its CSV
                self.found[self.link] = {"caption": self.caption, "rows": []}
            elif tag == "figcaption":
                self.caption, self.link = "", None
                self.cell = "caption"
            elif tag == "figure":
                self.link = None
            elif tag == "tr" and self.link:
                self.found[self.link]["rows"].append([])
            elif tag in ("td", "th") and self.link:
                self.cell = "td"

        def handle_endtag(self, tag):
            if tag in ("figcaption", "td", "th"):
                self.cell = None

        def handle_data(self, data):
            if self.cell == "caption":
                self.caption += data
            elif self.cell == "td" and self.link and self.found[self.link]["rows"]:
                self.found[self.link]["rows"][-1].append(data)

    parser = Tables()
    parser.feed((quick_report / "index.html").read_text())
    names = ("standing/oscillation.csv", "standing/liftoff.csv", "standing/slip.csv",
             "standing/legmass.csv", "walking/walks.csv", "walking/outside.csv")
    for name in names:
        table = parser.found[name]
        header, *lines = table["rows"]
        assert "runner" in header, f"{name}: no runner column in {header}"
        with open(quick_report / name, newline="") as fh:
            runners = [r["runner"] for r in csv.DictReader(line for line in fh if not line.startswith("#"))]
        assert [line[header.index("runner")] for line in lines] == runners, name
        assert runners and set(runners) == {"loop"}, f"{name}: runners {set(runners)}"
        assert "runner: what stepped the row" in table["caption"], f"{name}: {table['caption']!r}"


@pytest.mark.slow
def test_results_json_lists_every_section_run(quick_report):
    res = json.loads((quick_report / "results.json").read_text())
    assert [s["id"] for s in res["sections"]] == [sid for sid, _, _ in SECTIONS]
    status = [(s["id"], s["status"]) for s in res["sections"]]
    # a section needing an optional extra that is not installed is skipped (and only such a one)
    from legval.experiments.report import NEEDS_EXTRA

    expected = {sid: "skipped" if sid in NEEDS_EXTRA and not NEEDS_EXTRA[sid][1]() else "ok"
                for sid, _ in status}
    assert dict(status) == expected, status
    prov = res["provenance"]
    assert prov["versions"]["mujoco"] and prov.get("wall_time_s", 0) > 0 and prov.get("date"), prov


def test_section_without_its_extra_is_skipped_with_the_hint(tmp_path, monkeypatch):
    """The cross-engine section without Drake: shown as skipped with pip install 'legval[drake]', never run,
    and the report still succeeds (an optional extra is not a failure)."""
    from legval.experiments import report

    ran = []
    monkeypatch.setitem(report.NEEDS_EXTRA, "friction-engines",
                        ("pip install 'legval[drake]'", lambda: False))
    monkeypatch.setattr(report, "execute", lambda plan: ran.append(plan.sid))
    code = cli.main(["report", "--only", "friction-engines", "--out", str(tmp_path), "--quiet",
                     "--jobs", "1"])
    assert code == 0 and ran == []
    res = json.loads((tmp_path / "results.json").read_text())
    assert [(s["id"], s["status"]) for s in res["sections"]] == [("friction-engines", "skipped")]
    html = (tmp_path / "index.html").read_text()
    i = html.index("id='friction-engines'")
    assert "skipped" in html[i:i + 2000] and "legval[drake]" in html[i:i + 2000]


def test_page_is_rewritten_after_each_section(tmp_path, monkeypatch):
    """While the report runs, index.html shows the finished sections and marks the others."""
    from legval.experiments import report

    seen: list[str] = []
    real = report.execute

    def spy(plan):
        seen.append((tmp_path / "index.html").read_text())
        return real(plan)

    monkeypatch.setattr(report, "execute", spy)
    code = cli.main(["report", "--only", "static-figures", "standing-figures", "--out", str(tmp_path),
                     "--quiet", "--jobs", "1", "--no-cache"])
    assert code == 0
    first, second = seen
    assert "id='static-figures'" in first and "Running: this page is rewritten" in first
    assert "Waiting to run" in first and "in progress: 0 of 2 sections done" in first
    assert "static-figures/fig2.png" in second and "in progress: 1 of 2 sections done" in second
    final = (tmp_path / "index.html").read_text()
    assert "in progress" not in final and "standing-figures/fig3.png" in final


def test_assembled_video_and_figure_play_in_chromium(browser, tmp_path):
    """A section that wrote a PNG, an MP4 (sim.render) and a CSV: the page links and plays them."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from legval.sim.render import write_video

    sec = tmp_path / "demo"
    sec.mkdir()
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.plot([0, 1], [0, 1])
    fig.savefig(sec / "fig.png")
    plt.close(fig)
    ramp = np.linspace(0, 255, 12).astype(np.uint8)[:, None, None, None]
    write_video(sec / "video.mp4", np.broadcast_to(ramp, (12, 64, 96, 3)).copy(), fps=12)
    (sec / "table.csv").write_text("# provenance: {}\nx,F\n0.1,2.5\n")
    files = ["demo/fig.png", "demo/table.csv", "demo/video.mp4"]
    r = SectionResult("demo", "Demo", "legval demo", SectionStatus.OK, 0.1, files=files)
    page = tmp_path / "index.html"
    (tmp_path / "results.json").write_text("{}")  # the page links it (legval report writes it)
    errata = ("# E\n## Bolotnik & Kumakshev\n| eq. | printed | corrected | evidence |\n|---|---|---|---|\n"
              "| (1.1) | a | b | `tests/test_x.py::test_y` |\n")
    page.write_text(render_html([r], {"errata.md": errata}, {}, tmp_path))
    seen = browser.open(page)
    _check_page(page, seen, tmp_path)
    assert [v["src"] for v in seen["vids"]] == ["demo/video.mp4"]
    v = seen["vids"][0]
    # 12 frames at 12 fps: 1 s (the container may round by a frame)
    assert (v["w"], v["h"]) == (96, 64) and abs(v["duration"] - 1.0) <= 1 / 12 + 1e-9, v
    html_text = page.read_text()
    assert "# provenance" not in html_text, "a CSV comment line was shown as a table row"


def test_a_missing_image_is_caught(browser, tmp_path):
    """Negative control: the page check fails on an <img> whose file does not exist."""
    r = SectionResult("demo", "Demo", "legval demo", SectionStatus.OK, files=["demo/gone.png"])
    page = tmp_path / "index.html"
    (tmp_path / "results.json").write_text("{}")
    page.write_text(render_html([r], {}, {}, tmp_path))
    seen = browser.open(page)
    assert [i["w"] for i in seen["imgs"]] == [0]
    with pytest.raises(AssertionError, match="did not load"):
        _check_page(page, seen, tmp_path)


def test_equation_ledger_counts_are_on_the_page(tmp_path) -> None:
    """The page shows, per paper, the ledger's status counts as docs/equations.md has them."""
    from legval.experiments.common.equations import STATUSES, equation_counts
    from legval.experiments.report import equation_ledger_counts, render_html

    counts = equation_ledger_counts()
    assert counts == equation_counts(Path(__file__).resolve().parents[2] / "docs" / "equations.md")
    assert set(counts) == {"bolotnik-kumakshev", "beletsky-golubitskaya"}
    page = render_html([], {"equations.md": "# Equation ledger\n"}, {}, tmp_path, counts)
    for c in counts.values():
        row = "".join(f"<td>{c[s]}</td>" for s in STATUSES) + f"<td>{sum(c.values())}</td>"
        assert row in page, row


def test_the_page_names_its_mujoco_release_beside_the_version_matrix():
    """The contact-model doc's table of releases is static; the page says which release made it."""
    from legval.experiments.page.render import VERSION_MATRIX, docs_html

    doc = ("# Contact model\n\nMeasured on mujoco 4.0.1.\n\n" + VERSION_MATRIX
           + "\n| | MuJoCo 4.0.1 |\n|---|---|\n| x | 1 |\n<!-- version-matrix: end -->\n")
    html = "".join(docs_html({"contact-model.md": doc}, {"versions": {"mujoco": "9.9.9"}}))
    i = html.index("This page was made with mujoco 9.9.9")
    assert i < html.index("<table"), "the release is named before the table"
