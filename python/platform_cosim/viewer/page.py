"""The results page ``out/index.html``: every run and study of ``scripts/run-experiments`` on
one page that opens from disk with no network, each with its metrics table, its figures and a
3-D view of the platform moving (viewer.js, three.js inline; the PNGs are the files beside it).

    platform-cosim page --out out [--dist dist]      (= python -m platform_cosim.viewer.page)

It reads what the experiments wrote into ``out/`` (nothing is simulated here): the paper's
runs (``{run}_{mode}.csv``, ``..._motion_system.csv``, ``metrics.md``/``.json``, fig10-12),
the communication-step study (``step_sizes.*`` and its representative runs
``step_sizes_*.csv``), the robustness sweep (``robustness.*`` and ``robustness_worst_*.csv``),
the decoupling study, the motion-cueing manoeuvres (``cueing_*``), the campaigns' summaries
(``campaigns/*.summary.*``), the Rust CLI's runs (``out/cli``). A part whose files are missing is said to be missing on the page, never left
out silently. The geometry and the versions come from the FMUs in ``--dist``.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import html
import json
import sys
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import PlatformError
from ..fmu_files import runner_fmu_dir
from . import markdown, template
from .run_data import DEFAULT_RATE, run_payload, versions
from .run_view import CUEING_FILE, PLANT_FILE

MOTION_SYSTEM_FILE = "MotionSystem.fmu"
FMU_FILES = ("PneumaticPlatform.fmu", "CascadeController.fmu", "MotionSystem.fmu", "MotionCueing.fmu")
PAPER_RUNS = ("pulse", "sine")
PAPER_MODES = ("joint", "cascade", "cascade_ff")
MODE_TEXT = {
    "joint": "joint control only: the paper's joint controllers (7), (8) on the strokes, the "
             "references through the nominal inverse kinematics",
    "cascade": "the paper's cascade: joint loops at 1 ms inside a task-space loop at 60 ms",
    "cascade_ff": "the cascade with the feedforward of the actuators' models (issue 18)",
}
RUN_TEXT = {
    "pulse": "the paper's pulse run: three 30 mm heave pulses (docs/specification.md §6)",
    "sine": "the paper's sine run: roll, pitch and heave sines (docs/specification.md §6)",
}
PAPER_FIGURES = {
    "pulse": [("fig10_joint_displacements.png", "Fig. 10: joint displacements"),
              ("fig11_heave_error.png", "Fig. 11: heave error")],
    "sine": [("fig12_sine_tracking.png", "Fig. 12: sine tracking")],
}
MANOEUVRES = ("braking", "lane_change", "step_steer", "bump", "constant")


@dataclass
class Section:
    id: str
    group: str
    title: str
    body: str
    badge: tuple[str, str] | None = None
    runs: list[tuple[str, str]] = field(default_factory=list)  # (data key, button label)


class PageBuilder:
    """Collects the sections and the runs' data of one out/ directory."""

    def __init__(self, out: Path, dist: Path, rate: float = DEFAULT_RATE, log=print):
        self.out, self.dist, self.rate, self.log = out, dist, rate, log
        self.sections: list[Section] = []
        self.data: dict[str, dict] = {}
        self.plant = dist / PLANT_FILE
        if not self.plant.is_file():
            raise PlatformError(f"{self.plant}: missing; the page takes the geometry and the versions "
                                f"from the FMUs (pass --dist DIR)")
        self.cueing_fmu = dist / CUEING_FILE

    # ---- helpers -----------------------------------------------------------------------

    def json(self, name: str):
        path = self.out / name
        return json.loads(path.read_text()) if path.is_file() else None

    def blocks(self, name: str):
        path = self.out / name
        return markdown.parse(path.read_text(encoding="utf-8")) if path.is_file() else None

    def missing(self, what: str) -> str:
        return f"<p class=missing>Not in {html.escape(str(self.out))}: {html.escape(what)}.</p>"

    def add_run(self, key: str, csv: Path, title: str, plant_fmu: Path | None = None) -> bool:
        """Embeds the run of ``csv`` under ``key``; False if the file is missing."""
        if not csv.is_file():
            return False
        self.data[key] = run_payload(csv, title=title, plant_fmu=plant_fmu or self.plant,
                                     cueing_fmu=self.cueing_fmu, rate=self.rate, source=csv.name)
        return True

    def view_html(self, runs: list[tuple[str, str]]) -> str:
        if not runs:
            return ""
        buttons = "".join(f"<button data-run='{html.escape(k)}'>{html.escape(label)}</button>" for k, label in runs)
        sources = f"<div class=sources>{buttons}</div>" if len(runs) > 1 else ""
        return f"<h2>3-D view</h2>{sources}<div class=view-slot data-run='{html.escape(runs[0][0])}'></div>"

    def figures(self, items: list[tuple[str, str]]) -> str:
        shown = [(f, c) for f, c in items if (self.out / f).is_file()]
        lost = [f for f, _ in items if not (self.out / f).is_file()]
        out = ""
        if shown:
            out += "<h2>Figures</h2><div class=figures>" + "".join(
                f"<figure><a href='{html.escape(f)}'><img src='{html.escape(f)}' alt='{html.escape(c)}'></a>"
                f"<figcaption>{html.escape(c)} (<code>{html.escape(f)}</code>)</figcaption></figure>"
                for f, c in shown) + "</div>"
        if lost:
            out += self.missing(", ".join(lost))
        return out

    def files(self, names: list[str]) -> str:
        present = [n for n in names if (self.out / n).is_file()]
        if not present:
            return ""
        return "<h2>Files</h2><div class=files>" + "".join(
            f"<div><a href='{html.escape(n)}'>{html.escape(n)}</a></div>" for n in present) + "</div>"

    @staticmethod
    def criteria_table(criteria: list[dict], label: str) -> str:
        rows = [[label, c["quantity"], f"{c['value']:.4g} {c['unit']}", f"{c['op']} {c['threshold']:g} {c['unit']}",
                 "pass" if c["passed"] else "**FAIL**"] for c in criteria]
        return markdown.table_html(markdown.Table(["system", "minimum result", "measured", "required", ""],
                                                  ["left", "left", "right", "right", "left"], rows))

    @staticmethod
    def requirements_badge(requirements) -> tuple[str, str] | None:
        if not requirements:
            return None
        failed = sum(not r["passed"] for r in requirements)
        return (f"{failed} fail", "fail") if failed else (f"{len(requirements)} pass", "pass")

    # ---- sections ----------------------------------------------------------------------

    def paper_runs(self) -> None:
        metrics = self.json("metrics.json") or {}
        blocks = self.blocks("metrics.md")
        table = markdown.tables(blocks)[0] if blocks and markdown.tables(blocks) else None
        two = metrics.get("minimum_results", [])
        ms = metrics.get("motion_system", {}).get("minimum_results", [])
        step = metrics.get("motion_system", {}).get("communication_step_s", 0.01)
        for run in PAPER_RUNS:
            for mode in PAPER_MODES:
                key = f"{run}_{mode}"
                runs = []
                if self.add_run(key, self.out / f"{key}.csv", f"{run} / {mode}: two FMUs, 1 ms"):
                    runs.append((key, "two FMUs (PneumaticPlatform + CascadeController), 1 ms"))
                ms_key = f"{key}_motion_system"
                if self.add_run(ms_key, self.out / f"{ms_key}.csv",
                                f"{run} / {mode}: MotionSystem, {step * 1e3:g} ms", self.dist / MOTION_SYSTEM_FILE):
                    runs.append((ms_key, f"MotionSystem.fmu, {step * 1e3:g} ms"))
                body = [f"<h1>{run} / <code>{mode}</code></h1>",
                        f"<p class=lead>{html.escape(RUN_TEXT[run])}; mode <code>{mode}</code>, "
                        f"{html.escape(MODE_TEXT[mode])}. Through the two FMUs at 1 ms (the SPEC §6 master) "
                        f"and through MotionSystem.fmu at {step * 1e3:g} ms.</p>"]
                if not runs:
                    body.append(self.missing(f"{key}.csv"))
                body.append(self.view_html(runs))
                mine = [c for c in two if c["run"] == run and c["mode"] == mode]
                mine_ms = [c for c in ms if c["run"] == run and c["mode"].split(" ")[0] == mode]
                badge = None
                if mine or mine_ms:
                    body.append("<h2>Minimum results (docs/specification.md §6)</h2>")
                    body.append(self.criteria_table(mine, "two FMUs") if mine else "")
                    body.append(self.criteria_table(mine_ms, "MotionSystem") if mine_ms else "")
                    failed = sum(not c["passed"] for c in mine + mine_ms)
                    badge = (f"{failed} fail", "fail") if failed else ("pass", "pass")
                body.append("<h2>Metrics</h2>")
                if table is not None:
                    cols = ["unit", mode] + [h for h in table.header if h.startswith(f"{mode} (MotionSystem")]
                    sub = table.where_first(lambda c: c.startswith(f"{run}: ")).columns(cols)
                    sub.rows = [[r[0][len(run) + 2:]] + r[1:] for r in sub.rows]
                    sub.header = ["metric", "unit", "two FMUs, 1 ms"] + [f"MotionSystem, {step * 1e3:g} ms"] * (len(sub.header) - 3)
                    body.append(markdown.table_html(sub))
                else:
                    body.append(self.missing("metrics.md"))
                body.append(self.figures(PAPER_FIGURES[run]))
                body.append(self.files([f"{key}.csv", f"{ms_key}.csv", f"cli/{key}.csv"]))
                self.sections.append(Section(key, "The paper's runs", f"{run} / {mode}", "\n".join(body), badge, runs))

    def study(self, sid: str, title: str, md: str, js: str, figures: list[tuple[str, str]],
              run_glob: str | None, describe_run) -> None:
        blocks = self.blocks(md)
        report = self.json(js)
        body = [f"<h1>{html.escape(title)}</h1>"]
        runs = []
        if run_glob:
            # The two-FMU loop's runs first, then MotionSystem's.
            for csv in sorted(self.out.glob(run_glob), key=lambda p: ("motion_system" in p.stem, p.stem)):
                key = csv.stem
                label = describe_run(csv.stem)
                if self.add_run(key, csv, f"{title}: {label}", self._plant_for(csv)):
                    runs.append((key, label))
            if not runs:
                body.append(self.missing(f"{run_glob} (a representative run; written by the study)"))
        body.append(self.view_html(runs))
        body.append(self.figures(figures))
        body.append("<h2>Report</h2>")
        body.append(markdown.to_html(blocks[1:] if blocks and blocks[0].kind == "h1" else blocks, shift=2) if blocks
                    else self.missing(md))
        body.append(self.files([md, js] + [f"{k}.csv" for k, _ in runs]))
        badge = self.requirements_badge(report.get("requirements")) if isinstance(report, dict) else None
        self.sections.append(Section(sid, "Studies", title, "\n".join(body), badge, runs))

    def campaigns(self) -> None:
        """One section per campaign summary in out/campaigns/ (scripts/run-experiments runs
        campaigns/demo.toml there): its figure, its summary and its result tables."""
        for summary_md in sorted((self.out / "campaigns").glob("*.summary.md")):
            name = summary_md.name[: -len(".summary.md")]
            stem = f"campaigns/{name}"
            blocks = self.blocks(f"{stem}.summary.md")
            summary = self.json(f"{stem}.summary.json")
            body = [f"<h1>Campaign {html.escape(name)}</h1>",
                    "<p>A simulation campaign (docs/campaigns.md): every sample one task on dask, its "
                    "parameters drawn from the campaign file; the distributions of its metrics and the "
                    "fraction of samples failing each requirement.</p>",
                    self.figures([(f"{stem}.png", f"the metrics of campaign {name}, by design and mode")]),
                    "<h2>Summary</h2>",
                    markdown.to_html(blocks[1:] if blocks and blocks[0].kind == "h1" else blocks, shift=2),
                    self.files([f"{stem}.summary.md", f"{stem}.summary.json", f"{stem}.csv", f"{stem}.parquet"])]
            self.sections.append(Section(f"campaign_{name}", "Campaigns", name, "\n".join(body),
                                         self.campaign_badge(summary), []))

    @staticmethod
    def campaign_badge(summary) -> tuple[str, str] | None:
        """How many requirements fail on some sample, or that all pass on every sample."""
        if not isinstance(summary, dict) or not isinstance(summary.get("requirements"), dict):
            return None
        requirements = summary["requirements"].values()
        failing = sum(r.get("failing", 0) > 0 for r in requirements)
        not_ok = summary.get("status", {}).get("failed", 0) + summary.get("status", {}).get("lost", 0)
        if failing or not_ok:
            return (f"{failing} fail", "fail")
        return (f"{len(summary['requirements'])} pass", "pass")

    def _plant_for(self, csv: Path) -> Path:
        return self.dist / MOTION_SYSTEM_FILE if "motion_system" in csv.stem or "MotionSystem" in csv.stem else self.plant

    def cueing(self) -> None:
        blocks = self.blocks("cueing_metrics.md")
        meta = (self.json("cueing_metrics.json") or {}).get("meta", {})
        overview = [f"<h1>Motion cueing: overview</h1>"]
        overview.append(markdown.to_html(blocks[1:]) if blocks else self.missing("cueing_metrics.md"))
        self.sections.append(Section("cueing", "Motion cueing", "overview", "\n".join(overview)))
        for name in MANOEUVRES:
            png = self.out / f"cueing_{name}.png"
            csv = self.out / f"cueing_{name}.csv"
            if not png.is_file() and not csv.is_file():
                continue
            body = [f"<h1>Motion cueing: {name.replace('_', ' ')}</h1>",
                    "<p class=lead>Vehicle dynamics → MotionCueing → MotionSystem (cascade_ff), fmpy at "
                    f"{meta.get('step', 0.01) * 1e3:g} ms: the platform's motion for this manoeuvre, the "
                    "references of the washout as the ghost.</p>"]
            runs = []
            if self.add_run(f"cueing_{name}", csv, f"cueing: {name}", self.dist / MOTION_SYSTEM_FILE):
                runs.append((f"cueing_{name}", name))
            else:
                body.append(self.missing(f"cueing_{name}.csv (written by python -m platform_cosim.cueing)"))
            body.append(self.view_html(runs))
            if blocks:
                body.append("<h2>Metrics</h2>")
                caption = None
                for block in blocks:
                    if block.kind == "p":
                        caption = block.content
                    elif block.kind == "table" and block.content.header[0] == "manoeuvre":
                        # A table's own caption, the paragraph before it that ends in ':'.
                        if caption and caption.rstrip().endswith(":"):
                            body.append(f"<p>{markdown.inline(caption)}</p>")
                        body.append(markdown.table_html(block.content.where_first(lambda c: c == name)))
                        caption = None
            figures = [(f"cueing_{name}.png", f"{name}: perceived cues")]
            if (self.out / f"cueing_bound_{name}.png").is_file():  # the bound beside it (docs/cueing-bound.md)
                figures.append((f"cueing_bound_{name}.png", f"{name}: vehicle, classical washout and the bound, perceived"))
            body.append(self.figures(figures))
            body.append(self.files([f"cueing_{name}.csv", f"cueing_{name}.png"]))
            self.sections.append(Section(f"cueing_{name}", "Motion cueing", name.replace("_", " "), "\n".join(body), None, runs))

    def cli(self) -> None:
        metrics = self.json("metrics.json") or {}
        comparison = metrics.get("rust_cli_comparison") or {}
        rows = [[k, str(v.get("rows_fmu")), str(v.get("rows_cli")),
                 f"{max(v.get('max_abs_diff', {}).values(), default=float('nan')):.3g}",
                 "match" if v.get("matches") else "**DIFFER**"] for k, v in comparison.items()]
        body = ["<h1>The Rust CLI against the FMUs</h1>",
                "<p class=lead><code>target/release/platform simulate</code> runs the same models in process; "
                "every two-FMU run is compared with it row by row (largest |difference| over every column).</p>"]
        body.append(markdown.table_html(markdown.Table(["run", "rows (FMUs)", "rows (CLI)", "max |diff|", ""],
                                                       ["left", "right", "right", "right", "left"], rows))
                    if rows else self.missing("the CLI comparison in metrics.json (run with --cli)"))
        body.append(self.files(sorted(f"cli/{p.name}" for p in (self.out / "cli").glob("*.csv"))))
        failed = sum(not v.get("matches") for v in comparison.values())
        badge = ((f"{failed} differ", "fail") if failed else ("match", "pass")) if comparison else None
        self.sections.append(Section("cli", "Checks", "Rust CLI vs FMUs", "\n".join(body), badge))

    def all_files(self) -> None:
        names = sorted(str(p.relative_to(self.out)) for p in self.out.rglob("*") if p.is_file() and p.name != "index.html")
        self.sections.append(Section("files", "Checks", "all files", "<h1>All files in out/</h1>" + self.files(names)))

    # ---- the page ----------------------------------------------------------------------

    def versions_html(self) -> str:
        found = versions([self.dist / f for f in FMU_FILES])
        tools = sorted(set(found.values()))
        if len(tools) == 1:
            names = ", ".join(Path(k).stem for k in found)
            text = f"<b>{html.escape(tools[0])}</b> ({html.escape(names)})"
        else:
            text = " · ".join(f"{html.escape(k)} <b>{html.escape(v)}</b>" for k, v in found.items())
            text += " · <span class=warn>the FMUs come from different builds</span>"
        written = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
        return f"FMUs built by {text} · page written {written}"

    def build(self) -> str:
        self.paper_runs()
        self.study("step_sizes", "Communication step", "step_sizes.md", "step_sizes.json", [],
                   "step_sizes_*.csv", _describe_step_run)
        self.study("robustness", "Robustness sweep", "robustness.md", "robustness.json",
                   [("robustness.png", "payload × mode × design")], "robustness_worst_*.csv", _describe_robustness_run)
        self.study("decoupling", "Decoupling (cascade_ff)", "decoupling.md", "decoupling.json",
                   [("decoupling.png", "decoupling and tracking of cascade_ff")], None, None)
        self.cueing()
        self.campaigns()
        self.cli()
        self.all_files()
        nav, group = [], None
        for s in self.sections:
            if s.group != group:
                nav.append(f"<h3>{html.escape(s.group)}</h3>")
                group = s.group
            badge = f"<span class='badge {s.badge[1]}'>{html.escape(s.badge[0])}</span>" if s.badge else ""
            nav.append(f"<a href='#{s.id}'><span>{html.escape(s.title)}</span>{badge}</a>")
        # "s-" + the section's name: the address's #name is not an element's id, so the browser does
        # not scroll to it (page.js shows the section instead).
        sections = "\n".join(f"<section id='s-{s.id}' data-name='{s.id}'>{s.body}</section>" for s in self.sections)
        data = "\n".join(f"<script type='application/json' id='run-{html.escape(k)}'>{template.script_json(v)}</script>"
                         for k, v in self.data.items())
        values = template.viewer_values()
        values.update({
            "PAGE_CSS": template.asset("page.css"),
            "PAGE_JS": template.asset("page.js"),
            "VERSIONS": self.versions_html(),
            "NAV": "\n".join(nav),
            "SECTIONS": sections,
            "RUN_DATA": data,
        })
        return template.fill(template.asset("page.html"), values)


def _describe_step_run(stem: str) -> str:
    """``step_sizes_two_fmus_5ms_pulse_cascade`` → ``two FMUs at 5 ms: pulse / cascade``."""
    rest = stem[len("step_sizes_"):]
    for prefix, system in (("two_fmus_", "two FMUs"), ("motion_system_", "MotionSystem")):
        if rest.startswith(prefix):
            step, _, case = rest[len(prefix):].partition("_")
            run, _, mode = case.partition("_")
            return f"{system} at {step.replace('ms', ' ms')}: {run} / {mode}"
    return rest.replace("_", " ")


def _describe_robustness_run(stem: str) -> str:
    """``robustness_worst_paper_payload2_cascade_ff_pulse`` → ``paper design, payload 2, cascade_ff, pulse``."""
    design, _, rest = stem[len("robustness_worst_"):].partition("_")
    payload, _, rest = rest.partition("_")
    mode, _, run = rest.rpartition("_")
    return f"{design} design, payload {payload[len('payload'):]}, {mode}, {run}"


def write_page(out: Path, dist: Path, rate: float = DEFAULT_RATE) -> Path:
    """Writes ``out/index.html`` from what ``out/`` holds; returns its path."""
    if not out.is_dir():
        raise PlatformError(f"{out}: no such directory (run scripts/run-experiments first)")
    page = PageBuilder(out, dist, rate).build()
    path = out / "index.html"
    path.write_text(page, encoding="utf-8")
    return path


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="platform-cosim page", description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("out"), help="the experiments' output directory")
    parser.add_argument("--dist", type=Path, default=None,
                        help="the FMUs (geometry, versions); default: as platform_cosim.find_fmu finds them")
    parser.add_argument("--rate", type=float, default=DEFAULT_RATE, help="rows per second kept of each run")
    args = parser.parse_args(argv)
    dist = runner_fmu_dir(args.dist, [PLANT_FILE])
    try:
        path = write_page(args.out, dist, args.rate)
    except PlatformError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print(f"wrote {path} ({path.stat().st_size / 1e6:.1f} MB): open it in a browser")
    return 0


if __name__ == "__main__":
    sys.exit(main())
