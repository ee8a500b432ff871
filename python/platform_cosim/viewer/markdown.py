"""The Markdown that the experiments write (out/*.md: headings, paragraphs, bullet lists, pipe
tables, `code`, **bold**) as HTML for the results page, and the tables in it as rows, so the
page shows one run's rows of a study's table. Not a general Markdown implementation: the
reports are ours and use only this subset."""

from __future__ import annotations

import html
import re
from dataclasses import dataclass, field


@dataclass
class Table:
    header: list[str]
    align: list[str]
    rows: list[list[str]] = field(default_factory=list)

    def where_first(self, predicate) -> "Table":
        """The rows whose first cell satisfies ``predicate``."""
        return Table(self.header, self.align, [r for r in self.rows if predicate(r[0])])

    def columns(self, names: list[str]) -> "Table":
        """The first column and the named ones, in that order (names that exist)."""
        keep = [0] + [self.header.index(n) for n in names if n in self.header]
        return Table([self.header[i] for i in keep], [self.align[i] for i in keep],
                     [[r[i] for i in keep] for r in self.rows])


@dataclass
class Block:
    kind: str  # "h1".."h6", "p", "ul", "table"
    content: object


def _cells(line: str) -> list[str]:
    return [c.strip() for c in line.strip().strip("|").split("|")]


def parse(text: str) -> list[Block]:
    blocks: list[Block] = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if not line.strip():
            i += 1
            continue
        heading = re.match(r"^(#{1,6})\s+(.*)$", line)
        if heading:
            blocks.append(Block(f"h{len(heading.group(1))}", heading.group(2)))
            i += 1
        elif line.lstrip().startswith("|") and i + 1 < len(lines) and re.match(r"^\s*\|[\s:|-]+\|\s*$", lines[i + 1]):
            spec = _cells(lines[i + 1])
            align = ["right" if s.endswith(":") else "left" for s in spec]
            table = Table(_cells(line), align)
            i += 2
            while i < len(lines) and lines[i].lstrip().startswith("|"):
                table.rows.append(_cells(lines[i]))
                i += 1
            blocks.append(Block("table", table))
        elif re.match(r"^\s*[-*]\s+", line):
            items = []
            while i < len(lines) and lines[i].strip():
                if re.match(r"^\s*[-*]\s+", lines[i]):
                    items.append(re.sub(r"^\s*[-*]\s+", "", lines[i]))
                elif items:
                    items[-1] += " " + lines[i].strip()
                i += 1
            blocks.append(Block("ul", items))
        else:
            para = []
            while i < len(lines) and lines[i].strip() and not lines[i].lstrip().startswith(("|", "#")):
                para.append(lines[i].strip())
                i += 1
            blocks.append(Block("p", " ".join(para)))
    return blocks


def inline(text: str) -> str:
    """Escaped text with `code` and **bold**."""
    parts = re.split(r"(`[^`]*`)", text)
    out = []
    for part in parts:
        if part.startswith("`") and part.endswith("`") and len(part) >= 2:
            out.append(f"<code>{html.escape(part[1:-1])}</code>")
        else:
            out.append(re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", html.escape(part)))
    return "".join(out)


def table_html(table: Table, css: str = "data") -> str:
    head = "".join(f"<th style='text-align:{a}'>{inline(h)}</th>" for h, a in zip(table.header, table.align))
    body = "".join(
        "<tr>" + "".join(f"<td style='text-align:{a}'>{inline(c)}</td>" for c, a in zip(row, table.align)) + "</tr>"
        for row in table.rows
    )
    return f"<div class=table-wrap><table class={css}><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table></div>"


def to_html(blocks: list[Block], shift: int = 1) -> str:
    """The blocks as HTML, headings moved ``shift`` levels down (the page has its own h1)."""
    out = []
    for b in blocks:
        if b.kind.startswith("h"):
            level = min(6, int(b.kind[1]) + shift)
            out.append(f"<h{level}>{inline(b.content)}</h{level}>")
        elif b.kind == "p":
            out.append(f"<p>{inline(b.content)}</p>")
        elif b.kind == "ul":
            out.append("<ul>" + "".join(f"<li>{inline(x)}</li>" for x in b.content) + "</ul>")
        elif b.kind == "table":
            out.append(table_html(b.content))
    return "\n".join(out)


def tables(blocks: list[Block]) -> list[Table]:
    return [b.content for b in blocks if b.kind == "table"]
