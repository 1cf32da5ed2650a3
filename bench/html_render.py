"""Render time of a `ringtune html` page in headless chromium (Debian's, by selenium).

usage: /usr/bin/python3 bench/html_render.py PAGE.html [--runs N]

Loads PAGE from file:// with the network off, N times in one browser, and prints for each
load: the page script's own time from its start to data-ringtune-points being set
(data-ringtune-render-ms), the time from navigation start to that point (which includes
parsing the inline plotly.js), and the number of points drawn.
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
    a = ap.parse_args()
    o = webdriver.ChromeOptions()
    for arg in ["--headless=new", "--no-sandbox", "--disable-dev-shm-usage",
                "--enable-unsafe-swiftshader", "--use-angle=swiftshader", "--window-size=1600,1300"]:
        o.add_argument(arg)
    d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)
    d.set_network_conditions(offline=True, latency=0, download_throughput=0, upload_throughput=0)
    print("page %s, %.2f MiB" % (a.page, os.path.getsize(a.page) / 2**20))
    try:
        for run in range(a.runs):
            d.get("file://" + os.path.abspath(a.page))
            deadline = time.time() + 300
            while time.time() < deadline:
                points, error, ms, nav = d.execute_script(
                    "var r = document.documentElement; return [r.getAttribute('data-ringtune-points'),"
                    " r.getAttribute('data-ringtune-error'), r.getAttribute('data-ringtune-render-ms'),"
                    " performance.now()];")
                if points is not None or error is not None:
                    break
                time.sleep(0.05)
            if error is not None:
                raise SystemExit("script error: " + error)
            print("run %d: %s points, script start to drawn %s ms, navigation start to drawn <= %.0f ms"
                  % (run + 1, points, ms, nav))
    finally:
        d.quit()


if __name__ == "__main__":
    main()
