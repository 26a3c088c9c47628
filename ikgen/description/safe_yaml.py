"""YAML text -> a tree of :class:`Located` values, safely and with line numbers.

YAML is composed into nodes and converted by hand so that every value keeps its line number
and duplicate keys are caught (PyYAML's loader silently keeps the last one). Only the safe
core schema is used: no tags that construct Python objects. Aliases count against a budget
of values, so a "billion laughs" file is refused instead of expanded. Knows nothing of robots.
"""
from __future__ import annotations

import yaml

from ikgen._text import clip, one_line
from ikgen.errors import DescriptionError, did_you_mean

MAX_VALUES = 20_000       # YAML values after expanding aliases (a "billion laughs" file expands to 10^9)
MAX_DEPTH = 50            # nesting levels of mappings and lists


class Located:
    """A converted YAML value with the line it started on (1-based)."""

    __slots__ = ("value", "line")

    def __init__(self, value, line):
        self.value = value
        self.line = line


class Doc:
    """Structure checks bound to one file, for precise, one-line errors."""

    def __init__(self, source):
        self.source = source
        self.values_left = MAX_VALUES  # budget of converted YAML values (aliases count every time)

    def error(self, field, message, node=None):
        line = node.line if isinstance(node, Located) else node
        return DescriptionError(self.source, one_line(field), one_line(message), line)

    def mapping(self, node, field, required=(), optional=()):
        if not isinstance(node.value, dict):
            raise self.error(field, f"expected a mapping, found {kind(node.value)}", node)
        allowed = set(required) | set(optional)
        for key, (key_line, _) in node.value.items():
            if key not in allowed:
                raise self.error(join(field, key), f"unknown key '{key}'{did_you_mean(key, sorted(allowed))}; "
                                 f"expected one of: {', '.join(sorted(allowed))}", key_line)
        for key in required:
            if key not in node.value:
                raise self.error(field, f"missing required key '{key}'", node)
        return {k: v for k, (_, v) in node.value.items()}

    def sequence(self, node, field, min_len=0, length=None):
        if not isinstance(node.value, list):
            raise self.error(field, f"expected a list, found {kind(node.value)}", node)
        if length is not None and len(node.value) != length:
            raise self.error(field, f"expected a list of {length} entries, found {len(node.value)}", node)
        if len(node.value) < min_len:
            raise self.error(field, f"expected at least {min_len} entr{'y' if min_len == 1 else 'ies'}, "
                             f"found {len(node.value)}", node)
        return node.value

    def string(self, node, field):
        if not isinstance(node.value, str):
            raise self.error(field, f"expected a string, found {kind(node.value)}", node)
        return node.value


def join(field, key):
    """The dotted field name of ``key`` inside ``field`` ('joints[2]', 'base.xyz')."""
    if isinstance(key, int):
        return f"{field}[{key}]"
    return f"{field}.{key}" if field else str(key)


def kind(value):
    """What a converted value is, in words, for 'expected ..., found ...'."""
    return {dict: "a mapping", list: "a list", str: "a string", bool: "a boolean", type(None): "nothing (null)",
            int: "a number", float: "a number"}.get(type(value), type(value).__name__)


def parse_yaml_text(text, source, doc_type=Doc):
    """(doc, root) for one YAML document: ``doc`` a ``doc_type`` bound to ``source``, ``root``
    the :class:`Located` tree, its mappings as {key: (key_line, Located)}."""
    doc = doc_type(source)
    try:
        nodes = list(yaml.compose_all(text, Loader=yaml.SafeLoader))
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        line = mark.line + 1 if mark else None
        context_mark = getattr(exc, "context_mark", None)
        context = getattr(exc, "context", None)
        if context and context_mark and mark and context_mark.line != mark.line:
            problem += f" ({context} started on line {context_mark.line + 1})"
        if "'\\t'" in problem:
            problem += "; indent with spaces, not tabs"
        if isinstance(exc, yaml.reader.ReaderError):  # a forbidden character: no mark, only its offset
            line = text.count("\n", 0, exc.position) + 1
            code = exc.character if isinstance(exc.character, int) else ord(exc.character)
            problem = f"control character U+{code:04X} is not allowed in YAML text"
        raise DescriptionError(source, "", f"malformed YAML: {problem}", line) from None
    except RecursionError:
        raise DescriptionError(source, "", "malformed YAML: nesting is too deep") from None
    if not nodes or nodes[0] is None:
        raise DescriptionError(source, "", "file is empty; expected a YAML mapping with name, joints and "
                               "fk (FK-expression form) or convention (DH form)")
    if len(nodes) > 1:
        raise DescriptionError(source, "", f"found {len(nodes)} YAML documents (separated by '---'); "
                               "a robot file holds exactly one", nodes[1].start_mark.line + 1)
    return doc, _convert(nodes[0], doc)


# timestamp: a date such as 2024-01-31 is read as its text (a robot file has no dates to compute with)
_SCALAR_TAGS = {f"tag:yaml.org,2002:{t}" for t in ("str", "int", "float", "bool", "null", "timestamp")}
_COLLECTION_TAGS = {"tag:yaml.org,2002:map", "tag:yaml.org,2002:seq"}
_SCALAR_LOADER = yaml.SafeLoader("")


def _tag(tag):
    return "!!" + tag[len("tag:yaml.org,2002:"):] if tag.startswith("tag:yaml.org,2002:") else tag


def _convert(node, doc, path="", depth=0, active=None):
    """YAML node -> Located tree; mappings become {key: (key_line, Located)}.

    ``active``: ids of the collection nodes being converted (an alias to one of them is a cycle)."""
    line = node.start_mark.line + 1
    active = set() if active is None else active
    doc.values_left -= 1
    if doc.values_left < 0:
        raise doc.error(path, f"file holds more than {MAX_VALUES} values once YAML aliases (*name) are "
                        "expanded; a robot file needs far fewer (write the values out, or use fewer aliases)", line)
    if depth > MAX_DEPTH:
        raise doc.error(path, f"nesting is too deep (more than {MAX_DEPTH} levels)", line)
    if isinstance(node, (yaml.MappingNode, yaml.SequenceNode)) and node.tag not in _COLLECTION_TAGS:
        # never constructed anyway (only node trees are read), but refused so nobody relies on it
        raise doc.error(path, f"YAML tag {_tag(node.tag)} is not allowed in a robot file", line)
    if isinstance(node, (yaml.MappingNode, yaml.SequenceNode)):
        if id(node) in active:
            raise doc.error(path, "a YAML alias (*name) refers to a collection that contains it", line)
        active.add(id(node))
        try:
            return _convert_collection(node, doc, path, depth, active, line)
        finally:
            active.discard(id(node))
    if node.tag not in _SCALAR_TAGS:
        raise doc.error(path, f"YAML tag {_tag(node.tag)} is not allowed in a robot file", line)
    value = yaml.SafeLoader.construct_scalar(_SCALAR_LOADER, node)
    tag = node.tag
    try:
        if tag.endswith(":int"):
            value = _SCALAR_LOADER.construct_yaml_int(node)
        elif tag.endswith(":float"):
            value = _SCALAR_LOADER.construct_yaml_float(node)
        elif tag.endswith(":bool"):
            value = _SCALAR_LOADER.construct_yaml_bool(node)
        elif tag.endswith(":null"):
            value = None
    except ValueError:  # e.g. an integer of more than 4300 digits
        raise doc.error(path, f"cannot read the number {repr(clip(node.value, 40))}", line) from None
    return Located(value, line)


def _convert_collection(node, doc, path, depth, active, line):
    if isinstance(node, yaml.SequenceNode):
        return Located([_convert(v, doc, join(path, i), depth + 1, active) for i, v in enumerate(node.value)],
                       line)
    out = {}
    for key_node, value_node in node.value:
        key_line = key_node.start_mark.line + 1
        if not isinstance(key_node, yaml.ScalarNode):
            raise doc.error(path, "keys must be plain strings", key_line)
        if key_node.tag == "tag:yaml.org,2002:merge":
            raise doc.error(path, "YAML merge keys (<<) are not supported; write the keys out", key_line)
        if key_node.tag not in _SCALAR_TAGS:
            raise doc.error(path, f"YAML tag {_tag(key_node.tag)} is not allowed in a robot file", key_line)
        key = key_node.value
        if key in out:
            raise doc.error(join(path, key), f"duplicate key '{key}' (first given on line {out[key][0]})", key_line)
        out[key] = (key_line, _convert(value_node, doc, join(path, key), depth + 1, active))
    return Located(out, line)
