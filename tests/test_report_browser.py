"""The HTML report as an engineer sees it: rendered by a real headless Chromium (Debian's
package; `.ci/run` installs it when it is missing), then the screenshot inspected.

The page must show its tables with borders (the stylesheet applies: a stylesheet written with
doubled braces, as an f-string slip once did, is ignored by the browser and the borders vanish),
its figures (the coloured lines of the V-g plots reach the screen) and no link that leads
nowhere.
"""

from __future__ import annotations

import html.parser
import shutil
import subprocess
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest
import yaml

from tdesign.cli import main

ROOT = Path(__file__).parents[1]
BROWSERS = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")


def _browser() -> str | None:
    return next((path for name in BROWSERS if (path := shutil.which(name))), None)


class _Links(html.parser.HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.targets: list[str] = []

    def handle_starttag(self, tag, attrs) -> None:
        for name, value in attrs:
            if (tag, name) in (("img", "src"), ("a", "href"), ("link", "href")) and value:
                self.targets.append(value)


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("report")
    study = folder / "study.yaml"
    study.write_text(yaml.safe_dump({
        "name": "browser", "model": str(ROOT / "studies" / "models" / "dsm_ttail.yaml"),
        "analysis": {"kind": "envelope", "alpha_deg": [0.0, 4.0], "phi_st_deg": [0.0, 6.0]},
        "settings": {"n_modes": 6, "n_speeds": 12, "speed_max_mps": 40.0}}))
    out = folder / "out"
    assert main(["run", str(study), "--out", str(out)]) == 0
    return out / "report.html"


def test_every_link_and_figure_of_the_page_exists(report):
    links = _Links()
    links.feed(report.read_text())
    assert sum(target.endswith(".png") for target in links.targets) >= 3
    for target in links.targets:
        assert "://" not in target and (report.parent / target).is_file(), target


def test_the_page_renders_with_bordered_tables_and_its_figures(report, tmp_path):
    browser = _browser()
    if browser is None:
        pytest.skip("no headless Chromium on this machine (`apt-get install chromium`; "
                    ".ci/run installs it)")
    shot = tmp_path / "page.png"
    run = subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu",
                          "--hide-scrollbars", f"--screenshot={shot}",
                          "--window-size=1200,6000", report.as_uri()],
                         capture_output=True, text=True, timeout=120)
    assert shot.is_file(), run.stderr[-2000:]
    image = matplotlib.image.imread(shot)[..., :3]
    # the table borders: the stylesheet's #ccc (0.8 grey), a long horizontal run under
    # every row of every table
    grey = np.all(np.abs(image - 0.8) < 0.02, axis=-1)
    ruled = int((grey.sum(axis=1) > 300).sum())
    assert ruled >= report.read_text().count("<tr"), ruled
    # the figures: saturated colour (the V-g branches, the envelope curves), which text and
    # tables never have
    saturation = image.max(axis=-1) - image.min(axis=-1)
    assert (saturation > 0.3).mean() > 0.002
