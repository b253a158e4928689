"""``legval report`` opened in headless Chromium: every image and video resolves, the page is
not blank, results.json carries the page's sections; a screenshot is kept in test-artifacts/.

The browser is driven through chromedriver's W3C WebDriver HTTP API with the standard library
(no selenium). The tests skip, saying why, only when chromium or chromedriver is not installed
(``.ci/run`` installs the Debian packages ``chromium`` and ``chromium-driver`` where missing).
"""

from __future__ import annotations

import base64
import json
import shutil
import socket
import subprocess
import tempfile
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from legval.experiments import commands as cli
from legval.experiments.report import SectionResult, render_html

ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts"
CHROME_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
               "--disable-background-networking", "--disable-component-update", "--disable-sync",
               "--window-size=1280,1600"]
#: the cheap sections of the quick report (theory only, ~10 s on 2 cores)
QUICK = ["static-figures"]

#: waits for every <img> and <video> to load or fail, then reports what each resolved to
_MEDIA_JS = """
const done = arguments[0];
const imgs = [...document.images], vids = [...document.querySelectorAll('video')];
const wait = (el, ok, ev) => new Promise(r => { if (ok(el)) r(); else {
    el.addEventListener(ev, r, {once: true}); el.addEventListener('error', r, {once: true}); } });
Promise.all([...imgs.map(i => wait(i, x => x.complete, 'load')),
             ...vids.map(v => wait(v, x => x.readyState >= 2 || x.error, 'loadeddata'))]).then(() =>
  done({imgs: imgs.map(i => ({src: i.getAttribute('src'), w: i.naturalWidth, h: i.naturalHeight})),
        vids: vids.map(v => ({src: v.getAttribute('src'), w: v.videoWidth, h: v.videoHeight,
                              error: v.error && v.error.code, duration: v.duration})),
        links: [...document.querySelectorAll('a[href]')].map(a => a.getAttribute('href')),
        cells: [...document.querySelectorAll('table')].slice(1).flatMap(t =>
                 [...t.querySelectorAll('td')].map(td => td.innerText)),
        text: document.body.innerText.length,
        height: document.documentElement.scrollHeight}));
"""


class Browser:
    """A headless Chromium session behind chromedriver (W3C WebDriver over HTTP)."""

    def __init__(self) -> None:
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

    def _call(self, method: str, path: str, body: dict | None = None):
        req = urllib.request.Request(f"http://127.0.0.1:{self.port}{path}", method=method,
                                     data=None if body is None else json.dumps(body).encode(),
                                     headers={"Content-Type": "application/json"})
        with urllib.request.urlopen(req, timeout=60) as r:
            return json.loads(r.read())["value"]

    def open(self, path: Path) -> dict:
        """Load a local page, wait for its media; return what every <img>/<video>/<a> resolved to."""
        self._call("POST", f"/session/{self.sid}/url", {"url": path.resolve().as_uri()})
        self._call("POST", f"/session/{self.sid}/timeouts", {"script": 60_000})
        return self._call("POST", f"/session/{self.sid}/execute/async", {"script": _MEDIA_JS, "args": []})

    def screenshot(self, height: int) -> bytes:
        """PNG of the page, the window stretched to ``height`` px (capped at 8000)."""
        self._call("POST", f"/session/{self.sid}/window/rect", {"width": 1280, "height": min(height, 8000)})
        return base64.b64decode(self._call("GET", f"/session/{self.sid}/screenshot"))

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
    out = tmp_path_factory.mktemp("report")
    code = cli.main(["report", "--only", *QUICK, "--out", str(out), "--quiet"])
    assert code == 0, f"legval report --only {' '.join(QUICK)} exited {code}"
    return out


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


def test_quick_report_opens_in_chromium(browser, quick_report):
    page = quick_report / "index.html"
    seen = browser.open(page)
    _check_page(page, seen, quick_report)
    # Figs. 2-6 of the static paper: five PNGs (the figures command's contract)
    assert len(seen["imgs"]) >= 5, f"only {len(seen['imgs'])} images on the page"
    # not blank: the ledgers, tables and provenance are thousands of characters of text ...
    assert seen["text"] > 2000, f"the page shows only {seen['text']} characters"
    png = browser.screenshot(seen["height"])
    ARTIFACTS.mkdir(exist_ok=True)
    (ARTIFACTS / "report.png").write_bytes(png)
    std, inked = _png_stats(png)
    # ... and the rendered screenshot is not a white page: text and figures ink > 2 % of pixels
    # (a blank page has std 0 and 0 % ink)
    assert std > 5 and inked > 0.02, f"screenshot looks blank: std {std:.1f}, ink {inked:.3%}"


def _strings(obj) -> Iterator[str]:
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield str(k)
            yield from _strings(v)
    elif isinstance(obj, list):
        for v in obj:
            yield from _strings(v)
    else:
        yield str(obj)


def test_every_table_cell_on_the_page_is_in_results_json(browser, quick_report):
    """results.json carries every number of the page's tables (all tables but the contents)."""
    seen = browser.open(quick_report / "index.html")
    res = json.loads((quick_report / "results.json").read_text())
    # the docs are Markdown: the page shows them without the markup (`code`, **bold**, \| escapes)
    text = " ".join(" ".join(s.split()) for s in _strings(res))
    text = text.replace("**", "").replace("`", "").replace("\\|", "|")
    cells = [" ".join(c.split()) for c in seen["cells"]]
    assert len(cells) > 100, f"only {len(cells)} table cells on the page"
    missing = [c for c in cells if c not in text]
    assert not missing, f"{len(missing)} of {len(cells)} cells not in results.json, e.g. {missing[:5]}"


def test_results_json_lists_every_section_run(quick_report):
    res = json.loads((quick_report / "results.json").read_text())
    assert [s["id"] for s in res["sections"]] == QUICK
    assert all(s["status"] == "ok" for s in res["sections"]), res["sections"]
    prov = res["provenance"]
    assert "mujoco" in json.dumps(prov).lower() and prov.get("wall_time_s", 0) > 0, prov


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
    r = SectionResult("demo", "Demo", "legval demo", "ok", 0.1, files=files)
    page = tmp_path / "index.html"
    page.write_text(render_html([r], {"errata.md": "# E\n| a | b |\n|---|---|\n| 1 | 2 |"}, {}, tmp_path))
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
    r = SectionResult("demo", "Demo", "legval demo", "ok", files=["demo/gone.png"])
    page = tmp_path / "index.html"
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
    page = render_html([], {}, {}, tmp_path, counts)
    for c in counts.values():
        row = "".join(f"<td>{c[s]}</td>" for s in STATUSES) + f"<td>{sum(c.values())}</td>"
        assert row in page, row
