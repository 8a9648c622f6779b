"""``.. config-keys:: SCHEMA DEFAULTS``: the pipeline's config keys as a table, from its schema.

Every key of the JSON schema (``workflow/schemas/config.schema.yaml``; nested keys dotted,
items of a list of objects as ``key[].name``) with what the schema allows, whether it is
required, its value in the default config (``configs/config.yaml``; for a mapping, its
keys' rows have them) and its description:
the schema's, else the comment on the key's line in the default config. Both paths are
relative to the documentation's source folder; the page is rebuilt when either changes.
"""

import re
from pathlib import Path

import yaml
from docutils import nodes
from docutils.parsers.rst import directives
from sphinx.util.docutils import SphinxDirective


def _literal(text):
    return "``" + str(text).replace("`", "'") + "``" if str(text) else ""


def _inline(text):
    """Schema prose in the cells' markup: its backticked words as literals."""
    text = " ".join(str(text).split())
    return re.sub(r"`([^`]+)`", r"``\1``", text)


def _cell(text):
    """A table cell of ``text``: ````literal```` parts as literals, the rest as text."""
    para = nodes.paragraph()
    for k, part in enumerate(re.split(r"``(.+?)``", text)):
        if part:
            para += nodes.literal(part, part) if k % 2 else nodes.Text(part)
    entry = nodes.entry()
    entry += para
    return entry


def _table(header, rows, widths, classes):
    """A docutils table (what ``list-table`` builds), whatever the page's parser."""
    table = nodes.table(classes=["colwidths-given", *classes])
    group = nodes.tgroup(cols=len(header))
    table += group
    for w in widths:
        group += nodes.colspec(colwidth=w)
    head, body = nodes.thead(), nodes.tbody()
    group += head
    group += body
    for target, cells in ((head, [header]), (body, rows)):
        for cells_of_row in cells:
            row = nodes.row()
            for text in cells_of_row:
                row += _cell(text)
            target += row
    return table


def allowed(spec):
    """What a schema node allows, in words."""
    if "enum" in spec:
        return "one of " + ", ".join(_literal(v) for v in spec["enum"])
    kind = spec.get("type", "")
    if kind == "array":
        if "prefixItems" in spec:
            inner = "[" + "; ".join(allowed(p) for p in spec["prefixItems"]) + "]"
            return "list of pairs " + inner
        items = spec.get("items", {})
        n = ""
        if spec.get("minItems") and spec.get("minItems") == spec.get("maxItems"):
            n = f"{spec['minItems']} "
        elif spec.get("minItems"):
            n = f"≥ {spec['minItems']} "
        sub = allowed(items) if items else "values"
        for word in ("number", "integer", "string"):  # plural after "list of"
            if sub.startswith(word):
                sub = word + "s" + sub[len(word):]
        if items.get("type") == "object":
            sub = "objects (keys below)"
        return f"list of {n}{sub}".replace("list of list of", "list of lists of")
    bounds = []
    for key, sign in (("minimum", "≥"), ("exclusiveMinimum", ">"), ("maximum", "≤"),
                      ("exclusiveMaximum", "<")):
        if key in spec:
            bounds.append(f"{sign} {spec[key]}")
    text = {"number": "number", "integer": "integer", "string": "string",
            "boolean": "true or false", "object": "mapping (keys below)"}.get(kind, kind)
    if "pattern" in spec:
        text += " matching " + _literal(spec["pattern"])
    return " ".join([text, *bounds])


def walk(spec, prefix="", required=()):
    """(dotted key, node, required) for every key under ``spec``, depth first."""
    for key, node in spec.get("properties", {}).items():
        name = f"{prefix}{key}"
        yield name, node, key in required
        if node.get("type") == "object":
            yield from walk(node, name + ".", node.get("required", ()))
        items = node.get("items", {})
        if node.get("type") == "array" and items.get("type") == "object":
            yield from walk(items, name + "[].", items.get("required", ()))


def default_of(config, dotted):
    """The default config's value at ``dotted`` (lists of objects: the first item's)."""
    value = config
    for part in dotted.split("."):
        if part.endswith("[]"):
            value = value.get(part[:-2]) if isinstance(value, dict) else None
            value = value[0] if isinstance(value, list) and value else None
        else:
            value = value.get(part) if isinstance(value, dict) else None
        if value is None:
            return None
    return value


def comments(lines):
    """{dotted key: its comment} of a YAML file in block style.

    A key's comment is the one on its line, else the comment lines right above it (no
    blank line between).
    """
    out, stack, above = {}, [], []
    for line in lines:
        if re.match(r"^\s*#", line):
            above.append(line.strip().lstrip("#").strip())
            continue
        m = re.match(r"^(\s*)([A-Za-z0-9_-]+):(.*)$", line)
        if not m:
            above = []
            continue
        indent = len(m.group(1))
        while stack and stack[-1][0] >= indent:
            stack.pop()
        stack.append((indent, m.group(2)))
        comment = re.search(r"\s#\s*(.*)$", m.group(3))
        text = comment.group(1).strip() if comment else " ".join(above)
        if text:
            out[".".join(k for _, k in stack)] = text
        above = []
    return out


def _value(value):
    if value is None:
        return ""
    text = yaml.safe_dump(value, default_flow_style=True, width=10**6).strip()
    text = text.removesuffix("...").strip()
    return _literal(text if len(text) <= 60 else text[:57] + "...")


class ConfigKeys(SphinxDirective):
    """The directive: ``.. config-keys:: SCHEMA DEFAULTS``."""

    required_arguments = 2
    option_spec = {"class": directives.class_option}

    def run(self):
        """The table of every key, as docutils nodes."""
        src = Path(self.env.srcdir)
        schema_path, config_path = (src / a for a in self.arguments)
        for p in (schema_path, config_path):
            self.env.note_dependency(str(p))
        schema = yaml.safe_load(schema_path.read_text(encoding="utf-8"))
        text = config_path.read_text(encoding="utf-8")
        config, notes = yaml.safe_load(text), comments(text.splitlines())
        rows = []
        for name, node, req in walk(schema, required=schema.get("required", ())):
            meaning = node.get("description") or notes.get(name.replace("[]", ""), "")
            default = None if node.get("type") == "object" else default_of(config, name)
            shown = f"; default {_value(default)}" if default is not None else ""
            rows.append([
                _literal(name) + (" (required)" if req else ""),
                (allowed(node) or "-") + shown,
                _inline(meaning) or "-",
            ])
        header = ["key", "allowed; value in the default config", "meaning"]
        return [_table(header, rows, [26, 37, 37], ["config-keys"])]


def setup(app):
    """Register the directive."""
    app.add_directive("config-keys", ConfigKeys)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
