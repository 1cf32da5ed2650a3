"""The page of `ringtune html` in a real browser (Debian's chromium, headless, by selenium).

For a tune report and a compare report, written here by the binary under test, the test writes
the page, loads it from file:// with the network off, and checks:
  - it fetched nothing (every script and the data are inline) and raised no script error;
  - data-ringtune-points on the root element equals the number of front points in the report,
    and so does data-ringtune-parcoords (set when the parallel coordinates have drawn);
  - a brush on one objective's axis of the parallel coordinates (through the page's
    ringtunePage.brush, at exact values) leaves the counter, and the scatter matrix's
    selection, at the number of points this test counts in the report; a brush on a second
    objective's axis keeps the points within both ranges;
  - a selection in the scatter matrix greys the other points' lines in the parallel
    coordinates, and the counter says how many remain;
  - a real mouse drag along an objective's axis brushes it: the counter and the scatter matrix
    keep the report's points within the range the page says the brush spans;
  - "clear the brushes" brings the counter back to every point, and "hide penalised points"
    to the points that settled every scenario, diverged in none and are feasible;
  - "log axes for the objectives" makes an objective's parallel axis log where every value
    drawn (the front's and the baselines') is above zero, and leaves the others linear;
  - a real mouse click on the knee in the scatter matrix opens its card, whose gains are the
    report's number text bit for bit, whose command `ringtune pick` gives the same doubles (for
    the tune report), which lists its per-scenario metrics and draws its embedded trace (for a
    compare report too, evaluated on its family's config with no mismatch warning);
  - the card of another point (opened through plotly's click event) shows its gains bit for bit.
It saves a screenshot of each page into --artefacts.

usage: html_page_test.py --ringtune BIN --artefacts DIR
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By

GAINS = ["mu1", "mu2", "k", "k2", "k3", "vref_max"]


def fail(message):
    print("FAIL: " + message, file=sys.stderr)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)


def run(args, cwd):
    r = subprocess.run(args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        fail("%s exited %d:\n%s" % (" ".join(args), r.returncode, r.stderr))
    return r.stdout


def refused(args, cwd, message):
    r = subprocess.run(args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    check(r.returncode == 2, "%s: exit %d, expected 2" % (" ".join(args), r.returncode))
    check(message in r.stderr, "%s: stderr %r lacks %r" % (" ".join(args), r.stderr, message))


def check_refusals(bin_, work):
    """An existing page needs --force; the report and unknown trace points are refused."""
    run([bin_, "html", "tune.json"], work)  # the default FILE: tune.html
    check(os.path.exists(os.path.join(work, "tune.html")), "html wrote no tune.html")
    before = os.path.getmtime(os.path.join(work, "tune.html"))
    refused([bin_, "html", "tune.json"], work, "'tune.html' exists; use --force")
    check(os.path.getmtime(os.path.join(work, "tune.html")) == before, "a refused run touched tune.html")
    run([bin_, "html", "tune.json", "--force"], work)
    refused([bin_, "html", "tune.json", "--out", "tune.json", "--force"], work, "input")
    refused([bin_, "html", "tune.json", "--out", "x.html", "--traces", "knee,987654"], work,
            "no front point has evaluation id 987654")
    refused([bin_, "html", "compare.json", "--out", "x.html", "--traces", "knee"], work,
            "is a compare report")
    check(not os.path.exists(os.path.join(work, "x.html")), "a refused run wrote x.html")


def raw_report(path):
    """The report with every number as its text in the file."""
    with open(path) as f:
        return json.load(f, parse_float=str, parse_int=str)


def gains_text(point):
    return ",".join("%s=%s" % (n, "null" if point["gains"][n] is None else point["gains"][n])
                    for n in GAINS)


def browser():
    o = webdriver.ChromeOptions()
    # The page draws no WebGL: chromium's default headless rendering serves it.
    for a in ["--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--window-size=1600,1300",
              "--disable-background-networking", "--no-first-run"]:
        o.add_argument(a)
    o.binary_location = "/usr/bin/chromium"
    d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)
    d.set_script_timeout(120)
    return d


def load(d, page):
    d.set_network_conditions(offline=True, latency=0, download_throughput=0, upload_throughput=0)
    d.get("file://" + os.path.abspath(page))
    deadline = time.time() + 240
    while time.time() < deadline:
        points, parcoords, error = d.execute_script(
            "var r = document.documentElement; return [r.getAttribute('data-ringtune-points'), "
            "r.getAttribute('data-ringtune-parcoords'), r.getAttribute('data-ringtune-error')];")
        if parcoords is not None or error is not None:
            break
        time.sleep(0.25)
    check(error is None, "%s: script error: %s" % (page, error))
    check(points is not None, "%s: data-ringtune-points was not set in 240 s" % page)
    check(parcoords == points, "%s: the parallel coordinates drew %s points, the scatter matrix %s"
          % (page, parcoords, points))
    resources = d.execute_script(
        "return performance.getEntriesByType('resource').map(function (e) { return e.name; });")
    check(resources == [], "%s: the page fetched %s" % (page, resources))
    return int(points)


def counter(d):
    return int(d.find_element(By.ID, "counter").get_attribute("data-shown"))


def settle(d):
    """Waits for plotly's pending redraws (two animation frames)."""
    d.execute_async_script(
        "var done = arguments[0]; requestAnimationFrame(function () { "
        "requestAnimationFrame(function () { setTimeout(done, 50); }); });")


def splom_selected(d, traces):
    """Points selected (not greyed) in the first `traces` traces of the scatter matrix: the
    families' in its first panel."""
    return d.execute_script(
        "var g = document.getElementById('splom'); var n = 0;"
        "for (var t = 0; t < arguments[0]; ++t) { var s = g.data[t].selectedpoints;"
        "  n += s === undefined || s === null ? g.data[t].customdata.length : s.length; }"
        "return n;", traces)


def middle_half(report_points, name, among=None):
    """A range over the middle half of the distinct values of objective `name` (of the points
    `among`, default all), with its bounds between values."""
    values = sorted(set(float(p["objectives"][name]) for p in (among or report_points)))
    check(len(values) >= 4, "too few distinct %s values to brush" % name)
    a, b = len(values) // 4, (3 * len(values)) // 4
    lo = (values[a - 1] + values[a]) / 2 if a > 0 else values[0]
    hi = (values[b - 1] + values[b]) / 2
    return lo, hi


def within(report_points, ranges):
    """The points whose objectives lie in every range of `ranges` (name: (lo, hi))."""
    return [p for p in report_points
            if all(lo <= float(p["objectives"][n]) <= hi for n, (lo, hi) in ranges.items())]


def page_brush(d, name, lo, hi):
    """Brushes the parallel coordinates' axis of `name` to [lo, hi] exactly (lo None: clears)."""
    d.execute_async_script(
        "var done = arguments[3]; window.ringtunePage.brush(arguments[0], arguments[1], arguments[2])"
        ".then(function () { done(); });", name, lo, hi)
    settle(d)


def parcoords_kept(d):
    """Front points whose lines the parallel coordinates draw in colour (not greyed by a brush
    of either view), and the number of lines they draw."""
    return d.execute_script(
        "var rows = d3.selectAll('#parcoords .pc-lines path'), n = 0;"
        "rows.each(function (p) { var c = this.getAttribute('stroke');"
        "  if (p.index >= 0 && c !== '#d9d9d9' && c !== '#e3e3e3') ++n; });"
        "return [n, rows.size()];")


def check_views(d, report_points, families, expected, what):
    check(counter(d) == expected, "%s: counter %d, the report has %d" % (what, counter(d), expected))
    shown = splom_selected(d, families)
    check(shown == expected, "%s: the scatter matrix keeps %d points, expected %d" % (what, shown, expected))
    kept, lines = parcoords_kept(d)
    check(kept == expected, "%s: the parallel coordinates keep %d lines, expected %d" % (what, kept, expected))
    check(lines == len(report_points) + families,
          "%s: the parallel coordinates draw %d lines, for %d points and %d baselines" %
          (what, lines, len(report_points), families))
    text = d.find_element(By.ID, "counter").text
    check(text.startswith("%d of %d points" % (expected, len(report_points))), "%s: counter text %r" % (what, text))


def brush(d, report_points, objectives, families):
    """Brushes the middle half of the second objective's values and checks both views; then
    the middle half of the first objective's values among those points too, which keeps the
    points within both ranges."""
    k = 1 if len(objectives) > 1 else 0
    name = objectives[k]
    lo, hi = middle_half(report_points, name)
    kept = within(report_points, {name: (lo, hi)})
    expected = len(kept)
    check(0 < expected < len(report_points), "the brush [%r, %r] keeps %d" % (lo, hi, expected))
    page_brush(d, name, lo, hi)
    check_views(d, report_points, families, expected, "brush %s in [%r, %r]" % (name, lo, hi))
    if k == 0:
        return
    other = objectives[0]
    lo2, hi2 = middle_half(report_points, other, kept)
    both = len(within(report_points, {name: (lo, hi), other: (lo2, hi2)}))
    alone = len(within(report_points, {other: (lo2, hi2)}))
    # The intersection differs from either brush alone, so that a page that kept only the last
    # brush, or the union, fails.
    check(0 < both < expected and both < alone,
          "brushes %s and %s keep %d, alone %d and %d: not a test of the intersection" %
          (name, other, both, expected, alone))
    page_brush(d, other, lo2, hi2)
    check_views(d, report_points, families, both, "brushes %s and %s" % (name, other))
    page_brush(d, other, None, None)
    check_views(d, report_points, families, expected, "brush %s after clearing %s" % (name, other))


def splom_select(d, report_points, families):
    """A selection in the scatter matrix (plotly's selected event, of every third point) greys
    the other points' lines in the parallel coordinates; a deselect restores them."""
    chosen = list(range(0, len(report_points), 3))
    d.execute_script("document.getElementById('splom').emit('plotly_selected', {points: "
                     "arguments[0].map(function (i) { return {customdata: i}; })});", chosen)
    settle(d)
    check(counter(d) == len(chosen), "scatter-matrix selection: counter %d, selected %d" % (counter(d), len(chosen)))
    kept, _ = parcoords_kept(d)
    check(kept == len(chosen), "scatter-matrix selection: the parallel coordinates keep %d lines, "
          "selected %d" % (kept, len(chosen)))
    d.execute_script("document.getElementById('splom').emit('plotly_deselect');")
    settle(d)
    check(counter(d) == len(report_points), "after a deselect, counter %d" % counter(d))
    check(parcoords_kept(d)[0] == len(report_points), "after a deselect, the parallel coordinates "
          "keep %d lines" % parcoords_kept(d)[0])


def drag_brush(d, report_points, objectives, families):
    """A real mouse drag along the first objective's axis of the parallel coordinates, from 30 %
    to 75 % of its height; the page's brush range then keeps, in the counter and the scatter
    matrix, the report's points within it."""
    name = objectives[0]
    overlay = d.find_element(By.CSS_SELECTOR, 'g.pc-axis[data-key="objective:%s"] .overlay' % name)
    d.execute_script("arguments[0].scrollIntoView({block: 'center'});", overlay)
    settle(d)
    height = overlay.size["height"]
    check(height > 100, "the axis of %s is %d px high" % (name, height))
    y0, y1 = int(-0.2 * height), int(0.25 * height)  # from the overlay's centre
    ActionChains(d).move_to_element_with_offset(overlay, 0, y0).click_and_hold().pause(0.2) \
        .move_by_offset(0, (y1 - y0) // 2).pause(0.1).move_by_offset(0, (y1 - y0) - (y1 - y0) // 2) \
        .pause(0.2).release().perform()
    settle(d)
    r = d.execute_script("var r = window.ringtunePage.state.ranges[arguments[0]];"
                         "return r ? r[0] : null;", "objective:" + name)
    check(r is not None, "a drag along the axis of %s left no brush" % name)
    lo, hi = r
    check(lo < hi, "the drag's brush on %s is [%r, %r]" % (name, lo, hi))
    expected = len(within(report_points, {name: (lo, hi)}))
    check(0 < expected < len(report_points),
          "the drag's brush on %s [%r, %r] keeps %d of %d" % (name, lo, hi, expected, len(report_points)))
    check_views(d, report_points, families, expected, "drag on %s over [%r, %r]" % (name, lo, hi))


def click_knee(d, knee_trace):
    """A real mouse click on the knee's star in the scatter matrix's first panel (objective 1
    against objective 0: axes x and y2), whose traces are the families', the knee's, then the
    baselines'."""
    position = d.execute_script(
        "var g = document.getElementById('splom'), L = g._fullLayout, t = g.data[arguments[0]];"
        "var xa = L.xaxis, ya = L.yaxis2, r = g.getBoundingClientRect();"
        "if (t.name !== 'knee' || t.xaxis !== 'x' || t.yaxis !== 'y2') return null;"
        "return [xa._offset + xa.d2p(t.x[0]) - r.width / 2,"
        "        ya._offset + ya.d2p(t.y[0]) - r.height / 2];",
        knee_trace)
    check(position is not None, "trace %d of the scatter matrix is not the knee's in its first panel" % knee_trace)
    x, y = position
    splom = d.find_element(By.ID, "splom")
    d.execute_script("arguments[0].scrollIntoView({block: 'center'});", splom)
    settle(d)
    ActionChains(d).move_to_element_with_offset(splom, int(round(x)), int(round(y))).pause(0.5).click().perform()
    deadline = time.time() + 30
    while time.time() < deadline and not d.find_element(By.ID, "card").is_displayed():
        time.sleep(0.2)


def check_card(d, point, what):
    card = d.find_element(By.ID, "card")
    check(card.is_displayed(), "%s: no card shown" % what)
    check(card.get_attribute("data-point") == str(point["id"]),
          "%s: the card is of point %s, expected id %s" % (what, card.get_attribute("data-point"), point["id"]))
    shown = d.find_element(By.ID, "card-gains").text
    check(shown == gains_text(point), "%s: card gains %r, report %r" % (what, shown, gains_text(point)))


def check_log_axes(d, families, objectives):
    """Checks the log-axes box: the objectives' parallel axes whose values are all above zero
    become log (their label says so), the others stay linear; the counter stays."""
    before = counter(d)
    d.find_element(By.ID, "log-axes").click()
    settle(d)
    positives = 0
    for name in objectives:
        values = [float(p["objectives"][name]) for f in families for p in f["pareto"]]
        values += [float(f["baseline"]["objectives"][name]) for f in families]
        note = d.find_element(By.CSS_SELECTOR, 'g.pc-axis[data-key="objective:%s"] .pc-note' % name).text
        positive = min(values) > 0
        positives += positive
        check(note.endswith("log") == positive,
              "log axes: the axis of %s (least value %r) is labelled %r" % (name, min(values), note))
    check(positives > 0, "no objective has only positive values: the log axes are not tested")
    check(counter(d) == before, "log axes: counter %d, before %d" % (counter(d), before))
    d.find_element(By.ID, "log-axes").click()
    settle(d)


def check_page(d, bin_, work, report, name, artefacts):
    r = raw_report(os.path.join(work, report))
    compare = r["schema"] == "ringtune.compare/1"
    families = r["families"] if compare else [r]
    points = [p for f in families for p in f["pareto"]]
    page = name + ".html"
    run([bin_, "html", report, "--out", page], work)
    drawn = load(d, os.path.join(work, page))
    check(drawn == len(points), "%s: %d points drawn, the report has %d" % (page, drawn, len(points)))
    check(counter(d) == len(points), "%s: counter %d before any brush" % (page, counter(d)))

    brush(d, points, r["objectives"], len(families))
    d.find_element(By.ID, "reset").click()
    settle(d)
    check(counter(d) == len(points), "%s: after clearing, counter %d" % (page, counter(d)))
    splom_select(d, points, len(families))
    drag_brush(d, points, r["objectives"], len(families))
    d.save_screenshot(os.path.join(artefacts, name + "-brushed.png"))
    d.find_element(By.ID, "reset").click()
    settle(d)
    check(counter(d) == len(points), "%s: after clearing the drag, counter %d" % (page, counter(d)))

    # The knee of the first family, by a real click; its gains, its command and its trace.
    fam = families[0]
    knee = fam["pareto"][int(fam["knee"]["index"])]
    click_knee(d, len(families))
    check_card(d, knee, page + " knee click")
    # Its per-scenario metrics, one row per scenario of the batch, and its embedded trace
    # (for a compare report: evaluated on its family's config, matching the report).
    scenarios = int(r["scenarios"]) if not compare else None
    rows = d.execute_script("var t = document.querySelector('#card-scenarios table');"
                            "return t ? t.rows.length - 1 : -1;")
    check(rows > 0 and (compare or rows == scenarios),
          "%s: the knee's card has %d per-scenario rows, the report %s scenarios" % (page, rows, scenarios))
    check(not d.find_element(By.ID, "warning").is_displayed(),
          "%s: warning %r" % (page, d.find_element(By.ID, "warning").text))
    n = d.execute_script("var t = document.getElementById('card-trace');"
                         "return t && t.data ? t.data[0].x.length : -1;")
    check(0 < n <= 2000, "%s: the knee's card draws %d trace samples" % (page, n))
    if not compare:
        command = d.find_element(By.ID, "card-command").text
        check(command == "ringtune pick %s --point %s" % (report, knee["id"]), "command %r" % command)
        picked = run([bin_] + command.split()[1:], work).strip()
        as_doubles = lambda text: [float("inf") if v == "null" else float(v)
                                   for v in (kv.split("=")[1] for kv in text.split(","))]
        check(as_doubles(picked) == as_doubles(gains_text(knee)), "pick gives %r" % picked)

    # Another point (the last of the last family) through plotly's click event.
    other = families[-1]["pareto"][-1]
    index = len(points) - 1
    d.execute_script("document.getElementById('splom').emit('plotly_click', "
                     "{points: [{customdata: arguments[0]}]});", index)
    check_card(d, other, page + " plotly_click")

    total = None if compare else int(r["scenarios"])
    if not compare:
        settled_ok = sum(1 for p in points if int(p["settled"]) == total and p["feasible"]
                         and not any(f.startswith("diverged") for f in p["flags"]))
        d.find_element(By.ID, "hide-penalised").click()
        settle(d)
        check(counter(d) == settled_ok, "hide penalised: counter %d, expected %d" % (counter(d), settled_ok))
        d.find_element(By.ID, "hide-penalised").click()
        settle(d)
    check_log_axes(d, families, [str(o) for o in r["objectives"]])
    # Scroll the card into view for the screenshot; keep the page for the artefact.
    d.save_screenshot(os.path.join(artefacts, name + ".png"))
    print("%s: %d points, brush, clicks and card checked; screenshot %s" %
          (page, drawn, os.path.join(artefacts, name + ".png")))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ringtune", required=True)
    ap.add_argument("--artefacts", required=True)
    a = ap.parse_args()
    bin_ = os.path.abspath(a.ringtune)
    os.makedirs(a.artefacts, exist_ok=True)
    work = tempfile.mkdtemp(prefix="ringtune-html-")
    run([bin_, "tune", "builtin:ci_sanity", "--budget", "60", "--threads", "2", "--out", "tune.json"], work)
    run([bin_, "compare", "builtin:ci_sanity", "--budget", "40", "--threads", "2", "--out",
         "compare.json"], work)
    check_refusals(bin_, work)
    d = browser()
    try:
        check_page(d, bin_, work, "tune.json", "html-tune", a.artefacts)
        check_page(d, bin_, work, "compare.json", "html-compare", a.artefacts)
    finally:
        d.quit()
    print("ok")


if __name__ == "__main__":
    main()
