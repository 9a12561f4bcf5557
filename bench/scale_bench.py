#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""How `luxplan design --lights auto` grows with the building: time, CPU time and peak memory of
one end-to-end run (operator computed, not cached) per building size, and the growth exponents.

Usage: python3 bench/scale_bench.py [--sizes 25,50,100,200,400] [--rooms-per-storey 33]
           [--timeout SEC] [--luxplan PATH] [--photometry FILE] [--work DIR]
           [--spacing M] [--open-plan-areas A,B,...]

For each size N it generates an office building with tools/make_office_building.py:
S = max(1, round(N / R)) storeys (R = --rooms-per-storey, default 33) of round(N / S) rooms each
(half up; the building has S * round(N / S) rooms, which the table shows), and runs

    luxplan design BUILDING.plan.json --lights auto --photometry data/photometry/sample_01.ldt \\
        --no-cache --cache WORK/cache --out WORK/N/layout.json --json WORK/N/design.json

(and --spacing M when given) under /usr/bin/time -v; XDG_CACHE_HOME also points into WORK, so no
cache is read or written anywhere else. It records the wall seconds, the CPU seconds (user +
system), the peak resident set size (MiB) and the exit code: 0, or 3 when some room fails its
requirements, are results; anything else is an error (its log is named). A run that passes
--timeout (default 1800 s) is killed and recorded as such, and the larger sizes are skipped.
Without /usr/bin/time the CPU time and peak RSS come from resource.getrusage(RUSAGE_CHILDREN)
(the peak is then the largest of all runs so far, which is the current run's while sizes grow).

The growth exponent of each quantity is the least-squares slope of log(value) on log(rooms) over
the sizes that finished (0 or 3), null with fewer than two. The script prints progress on stderr
(the size that is running, the path of the log that receives luxplan's stderr, and every minute
the time so far and that log's last line), then a table and, as the last line of stdout, one
JSON object:

    {"bench": "scale", "sizes": [...], "rooms": [...], "storeys": [...], "wall_s": [...],
     "cpu_s": [...], "rss_mib": [...], "exit": [...], "status": [...],
     "exponents": {"wall": ..., "cpu": ..., "rss": ...}, ...}

Lists follow --sizes; a size that did not finish has null values. WORK (default: a new
directory under the system's temporary directory) keeps every building, layout, design JSON and
log; it is not removed. Python 3 standard library only.

Cost: a full run takes a long time and every core; run it on a quiet machine. One try on 2 cores
shared with a compiler: the 25-room building's operator took under a minute and its 300 m2
open-plan office 27 s (50 lights), but after 9 minutes the search had finished only 2 of its 25
rooms (the log does not say which rooms were in progress; the 500 m2 open-plan office is a likely
one). --open-plan-areas 100,150 makes smaller open-plan offices. design's candidate cells are the
building's longest side / 64 unless --spacing is given (1.6 m at 25 rooms, 1.8 m from 100 rooms
up with 33 rooms a storey).
"""
import argparse
import json
import math
import os
import resource
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import make_office_building  # noqa: E402  (tools/ is not a package)
from office_plan import dump  # noqa: E402

TIME = "/usr/bin/time"
FINISHED = (0, 3)  # 3: the design finished and wrote its outputs, but some room fails
HEARTBEAT_S = 60   # a progress line on stderr at least this often while a run goes on


def log(message):
    print(message, file=sys.stderr, flush=True)


def last_line(path):
    """The last non-empty line of a log (its last 4 KiB), or ''."""
    try:
        with open(path, "rb") as f:
            f.seek(max(0, os.path.getsize(path) - 4096))
            text = f.read().decode("utf-8", "replace")
        lines = [line.strip() for line in text.splitlines() if line.strip()]
        return lines[-1][:160] if lines else ""
    except OSError:
        return ""


def parse_sizes(text):
    try:
        sizes = [int(s) for s in text.split(",") if s.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a comma-separated list of room counts")
    if not sizes or any(s < 1 for s in sizes):
        raise argparse.ArgumentTypeError(f"{text!r}: give positive room counts, e.g. 25,50,100")
    return sizes


def parse_time_v(path):
    """User, system seconds and peak RSS (KiB) from GNU time's -v report, or None."""
    values = {}
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                key, _, value = line.strip().rpartition(": ")
                values[key] = value
        return (float(values["User time (seconds)"]), float(values["System time (seconds)"]),
                int(values["Maximum resident set size (kbytes)"]))
    except (OSError, KeyError, ValueError):
        return None


def run_size(options, size, work):
    """Generates the building of `size` rooms and runs the design on it; returns a result dict."""
    storeys = max(1, make_office_building.half_up(size / options.rooms_per_storey))
    per_storey = make_office_building.half_up(size / storeys)
    result = {"size": size, "storeys": storeys, "rooms": storeys * per_storey, "wall_s": None, "cpu_s": None,
              "rss_mib": None, "exit": None, "status": "not run"}
    if per_storey < make_office_building.MIN_ROOMS_PER_STOREY:
        result["status"] = f"too small ({per_storey} rooms per storey)"
        return result
    directory = os.path.join(work, str(size))
    os.makedirs(directory, exist_ok=True)
    plan, summary = make_office_building.build(storeys, per_storey, options.open_plan_areas)
    building = os.path.join(directory, "building.plan.json")
    with open(building, "w", encoding="utf-8") as f:
        f.write(dump(plan) + "\n")
    result["floor_area_m2"] = summary["floor_area_m2"]
    result["open_plan_m2"] = summary["open_plan_m2"]
    stderr_log = os.path.join(directory, "luxplan.stderr.log")
    stdout_log = os.path.join(directory, "luxplan.stdout.log")
    time_report = os.path.join(directory, "time-v.txt")
    design_json = os.path.join(directory, "design.json")
    command = [options.luxplan, "design", building, "--lights", "auto", "--photometry", options.photometry,
               "--no-cache", "--cache", os.path.join(work, "cache"),
               "--out", os.path.join(directory, "layout.json"), "--json", design_json]
    if options.spacing:
        command += ["--spacing", f"{options.spacing:g}"]
    use_time = os.access(TIME, os.X_OK)
    if use_time:
        command = [TIME, "-v", "-o", time_report] + command
    env = dict(os.environ, XDG_CACHE_HOME=os.path.join(work, "xdg-cache"))
    log(f"[scale] {size} rooms requested: {result['rooms']} rooms, {storeys} storey(s) of {per_storey}, "
        f"{summary['floor_area_m2']:g} m2 ({building})")
    log(f"[scale]   running luxplan design (timeout {options.timeout:g} s); its stderr goes to {stderr_log}")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    with open(stderr_log, "w") as err, open(stdout_log, "w") as out:
        process = subprocess.Popen(command, stdout=out, stderr=err, env=env, start_new_session=True)
        code = None
        while code is None:
            left = options.timeout - (time.monotonic() - start)
            if left <= 0:
                os.killpg(process.pid, signal.SIGKILL)  # /usr/bin/time and luxplan: their own session
                process.wait()
                break
            try:
                code = process.wait(timeout=min(left, HEARTBEAT_S))
            except subprocess.TimeoutExpired:
                log(f"[scale]   {size} rooms: {time.monotonic() - start:.0f} s so far; luxplan: "
                    f"{last_line(stderr_log) or '(nothing yet)'}")
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    result["wall_s"] = round(wall, 3)
    result["log"] = stderr_log
    if code is None:
        result["status"] = "timeout"
        log(f"[scale]   timed out after {wall:.0f} s")
        return result
    result["exit"] = code
    report = parse_time_v(time_report) if use_time else None
    if report:
        user, system, rss_kib = report
    else:
        user = after.ru_utime - before.ru_utime
        system = after.ru_stime - before.ru_stime
        rss_kib = after.ru_maxrss  # Linux: KiB, the largest of all children so far
        result["rusage_fallback"] = True
    result["cpu_s"] = round(user + system, 3)
    result["rss_mib"] = round(rss_kib / 1024, 1)
    result["status"] = "ok" if code in FINISHED else "error"
    if code in FINISHED:
        try:
            with open(design_json, encoding="utf-8") as f:
                doc = json.load(f)
            seconds = doc.get("seconds", {})
            result.update({"lights": doc.get("lights"), "rooms_passing": doc.get("rooms_passing"),
                           "operator_s": seconds.get("operator"),
                           "design_s": seconds.get("design_all_counts"), "check_s": seconds.get("check")})
        except (OSError, ValueError):
            pass
        log(f"[scale]   exit {code} in {wall:.1f} s, CPU {user + system:.1f} s, "
            f"peak RSS {rss_kib / 1024:.0f} MiB")
    else:
        log(f"[scale]   luxplan failed with exit code {code}; see {stderr_log}")
        try:
            with open(stderr_log, encoding="utf-8", errors="replace") as f:
                tail = f.read()[-2000:]
            if tail:
                log(tail.rstrip())
        except OSError:
            pass
    return result


def slope(xs, ys):
    """Least-squares slope of log(y) on log(x), or None with fewer than two usable points."""
    points = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x and y and x > 0 and y > 0]
    if len(points) < 2:
        return None
    mx = sum(p[0] for p in points) / len(points)
    my = sum(p[1] for p in points) / len(points)
    sxx = sum((p[0] - mx) ** 2 for p in points)
    if sxx == 0:
        return None
    return round(sum((p[0] - mx) * (p[1] - my) for p in points) / sxx, 3)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes", type=parse_sizes, default=[25, 50, 100, 200, 400],
                        help="room counts, comma-separated (default 25,50,100,200,400)")
    parser.add_argument("--rooms-per-storey", type=int, default=33,
                        help="storeys = max(1, round(rooms / this)) (default 33)")
    parser.add_argument("--timeout", type=float, default=1800, help="seconds per run (default 1800)")
    parser.add_argument("--luxplan", default=os.path.join(ROOT, "build/release/src/cli/luxplan"),
                        help="the luxplan binary (default build/release/src/cli/luxplan)")
    parser.add_argument("--photometry", default=os.path.join(ROOT, "data/photometry/sample_01.ldt"),
                        help="the luminaire to place (default data/photometry/sample_01.ldt)")
    parser.add_argument("--work", default=None,
                        help="directory for buildings, outputs and logs (default: a new temporary one)")
    parser.add_argument("--spacing", type=float, default=None,
                        help="candidate cell size in m, passed to design (default: design's own, the "
                             "building's longest side / 64)")
    parser.add_argument("--open-plan-areas", type=make_office_building.parse_areas,
                        default=make_office_building.OPEN_PLAN_AREAS,
                        help="areas of the open-plan offices in m2, in turn (default: the generator's)")
    options = parser.parse_args()
    if options.spacing is not None and options.spacing <= 0:
        parser.error("--spacing must be positive")
    if options.rooms_per_storey < make_office_building.MIN_ROOMS_PER_STOREY:
        parser.error(f"--rooms-per-storey must be at least {make_office_building.MIN_ROOMS_PER_STOREY}")
    if options.timeout <= 0:
        parser.error("--timeout must be positive")
    options.luxplan = os.path.abspath(options.luxplan)
    if not (os.path.isfile(options.luxplan) and os.access(options.luxplan, os.X_OK)):
        parser.error(f"{options.luxplan}: no luxplan executable there (build it, or give --luxplan PATH)")
    options.photometry = os.path.abspath(options.photometry)
    if not os.path.isfile(options.photometry):
        parser.error(f"{options.photometry}: no such photometry file")
    work = os.path.abspath(options.work) if options.work else tempfile.mkdtemp(prefix="luxplan-scale-")
    os.makedirs(os.path.join(work, "cache"), exist_ok=True)
    log(f"[scale] work directory {work}")
    if not os.access(TIME, os.X_OK):
        log(f"[scale] {TIME} not found (Debian package `time`): CPU and peak RSS from getrusage instead")

    results, stop = [], None
    for size in options.sizes:
        if stop:
            results.append({"size": size, "storeys": None, "rooms": None, "wall_s": None, "cpu_s": None,
                            "rss_mib": None, "exit": None, "status": f"skipped ({stop})"})
            log(f"[scale] {size} rooms: skipped ({stop})")
            continue
        result = run_size(options, size, work)
        results.append(result)
        if result["status"] == "timeout":
            stop = f"{size} rooms timed out"

    print(f"{'rooms':>6} {'storeys':>7} {'wall s':>9} {'CPU s':>9} {'RSS MiB':>8} {'exit':>5}  status")
    for res in results:
        def cell(value, width, fmt):
            return f"{'-':>{width}}" if value is None else f"{value:>{width}{fmt}}"
        print(f"{cell(res['rooms'], 6, '')} {cell(res['storeys'], 7, '')} {cell(res['wall_s'], 9, '.1f')} "
              f"{cell(res['cpu_s'], 9, '.1f')} {cell(res['rss_mib'], 8, '.0f')} {cell(res['exit'], 5, '')}  "
              f"{res['status']}")
    done = [res for res in results if res["status"] == "ok"]
    rooms = [res["rooms"] for res in done]
    exponents = {key: slope(rooms, [res[field] for res in done])
                 for key, field in (("wall", "wall_s"), ("cpu", "cpu_s"), ("rss", "rss_mib"))}
    print("growth exponents (log-log least squares over the finished sizes): "
          + ", ".join(f"{k} {'-' if v is None else f'{v:.2f}'}" for k, v in exponents.items()))

    def column(key):
        return [res.get(key) for res in results]

    print(json.dumps({
        "bench": "scale", "sizes": options.sizes, "rooms": column("rooms"), "storeys": column("storeys"),
        "wall_s": column("wall_s"), "cpu_s": column("cpu_s"), "rss_mib": column("rss_mib"),
        "exit": column("exit"), "status": column("status"), "exponents": exponents,
        "lights": column("lights"), "rooms_passing": column("rooms_passing"),
        "operator_s": column("operator_s"), "design_s": column("design_s"), "check_s": column("check_s"),
        "floor_area_m2": column("floor_area_m2"), "open_plan_m2": column("open_plan_m2"),
        "spacing_m": options.spacing, "timeout_s": options.timeout,
        "luxplan": options.luxplan, "photometry": os.path.relpath(options.photometry, ROOT),
        "time_v": os.access(TIME, os.X_OK), "cpus": os.cpu_count(), "work": work,
    }))
    return 0


if __name__ == "__main__":
    sys.exit(main())
