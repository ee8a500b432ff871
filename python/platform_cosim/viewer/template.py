"""The page assets (``assets/``) and the one substitution that fills them: ``@NAME@`` markers
replaced in a single pass, so injected text (three.js, the run's data) is never scanned again.
The Rust command ``platform view`` (src/bin/platform/view.rs) includes the same assets and
fills them the same way: one page, two front doors."""

from __future__ import annotations

import html
import json
import re
from functools import lru_cache
from pathlib import Path

ASSETS = Path(__file__).resolve().parent / "assets"
_MARKER = re.compile(r"@([A-Z_]+)@")


@lru_cache(maxsize=None)
def asset(name: str) -> str:
    """The text of an asset file, e.g. ``viewer.js`` or ``vendor/three.min.js``."""
    return (ASSETS / name).read_text(encoding="utf-8")


def fill(template: str, values: dict[str, str]) -> str:
    """``template`` with every ``@NAME@`` replaced by ``values[NAME]``; a marker without a
    value is an error (a template and its writer out of step)."""

    def replace(match: re.Match) -> str:
        name = match.group(1)
        if name not in values:
            raise KeyError(f"the page template has a marker @{name}@ that nothing fills")
        return values[name]

    return _MARKER.sub(replace, template)


def script_json(value) -> str:
    """``value`` as JSON that is safe inside a ``<script>`` element: every ``<`` escaped (JSON
    has them only inside strings, where ``\\u003c`` means the same)."""
    return json.dumps(value, separators=(",", ":"), allow_nan=False).replace("<", "\\u003c")


def viewer_values() -> dict[str, str]:
    """The markers every page with a 3-D view fills: the renderer, the viewer, its style."""
    return {
        "THREE_JS": asset("vendor/three.min.js"),
        "VIEWER_JS": asset("viewer.js"),
        "VIEWER_CSS": asset("viewer.css"),
    }


def single_view(run: dict) -> str:
    """The self-contained page of one run (assets/view.html)."""
    values = viewer_values()
    values["TITLE"] = html.escape(run["title"])
    values["RUN_JSON"] = script_json(run)
    return fill(asset("view.html"), values)
