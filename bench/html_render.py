"""Render time of a `ringtune html` page in headless chromium (Debian's, by selenium).

usage: /usr/bin/python3 bench/html_render.py PAGE.html [--runs N] [--swiftshader]

Loads PAGE from file:// with the network off, N times in one browser, and prints for each
load the number of points drawn and the times from navigation start (which include parsing
the inline plotly.js and d3) to the page's performance marks
  - ringtune-points (data-ringtune-points set): the scatter matrix, the counter and the cards
    are ready;
  - ringtune-parcoords (data-ringtune-parcoords set): the parallel coordinates (SVG, drawn
    with d3) are drawn too, and the browser has painted them;
and the page script's own times from its start to each (data-ringtune-render-ms,
data-ringtune-parcoords-ms). The first load in a fresh browser also compiles plotly.js and d3;
the later loads reuse the browser's compiled code.

The browser is headless chromium as it starts by default. --swiftshader starts it with
--enable-unsafe-swiftshader --use-angle=swiftshader, the software GL a page with WebGL needs
on a machine without a GPU, which composites the frames through that GL.
"""
import argparse
import os
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("page")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--swiftshader", action="store_true",
                    help="render through SwiftShader's software GL (as a WebGL page needs)")
    a = ap.parse_args()
    o = webdriver.ChromeOptions()
    args = ["--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--window-size=1600,1300"]
    if a.swiftshader:
        args += ["--enable-unsafe-swiftshader", "--use-angle=swiftshader"]
    for arg in args:
        o.add_argument(arg)
    d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)
    d.set_network_conditions(offline=True, latency=0, download_throughput=0, upload_throughput=0)
    print("page %s, %.2f MiB" % (a.page, os.path.getsize(a.page) / 2**20))
    try:
        for run in range(a.runs):
            d.get("file://" + os.path.abspath(a.page))
            deadline = time.time() + 300
            while time.time() < deadline:
                points, error, pc = d.execute_script(
                    "var r = document.documentElement; return [r.getAttribute('data-ringtune-points'),"
                    " r.getAttribute('data-ringtune-error'), r.getAttribute('data-ringtune-parcoords')];")
                if pc is not None or error is not None:
                    break
                time.sleep(0.05)
            if error is not None:
                raise SystemExit("script error: " + error)
            marks, ms, pc_ms = d.execute_script(
                "var r = document.documentElement, m = {};"
                "performance.getEntriesByType('mark').forEach(function (e) { m[e.name] = e.startTime; });"
                "return [m, r.getAttribute('data-ringtune-render-ms'), r.getAttribute('data-ringtune-parcoords-ms')];")
            print("run %d: %s points; navigation start to points drawn %.0f ms, to parallel coordinates "
                  "drawn %.0f ms; script start to each %s ms, %s ms"
                  % (run + 1, points, marks["ringtune-points"], marks["ringtune-parcoords"], ms, pc_ms))
    finally:
        d.quit()


if __name__ == "__main__":
    main()
