"""The ``quatspline`` argument parser with its texts as reST, for sphinx-argparse.

The command's descriptions are plain text for ``--help`` (module docstrings with indented
example lines, ``*`` in glob patterns, backticked commands); sphinx-argparse parses them as
reST. :func:`parser` returns :func:`quatspline.cli.build_parser`'s parser with every
description and help escaped: ``*`` and ``|`` literal, backticked words as literals,
and the indented lines after ``Example:``/``Examples:`` as a literal block.
"""

import argparse
import re

from quatspline.cli import build_parser


def rest(text):
    """Plain ``--help`` text as reST that renders the same words."""
    if not text:
        return text
    text = re.sub(r"([*|\\])", r"\\\1", text)
    text = re.sub(r"`([^`]+)`", r"``\1``", text)
    text = re.sub(r"(\w)_(?=[\s,.;:)]|$)", r"\1\\_", text)
    return re.sub(r"^(Examples?):[ \t]*\n", r"\1::\n\n", text, flags=re.M)


def _convert(p):
    p.description = rest(p.description)
    p.epilog = rest(p.epilog)
    for action in p._actions:
        if action.help not in (None, argparse.SUPPRESS):
            action.help = rest(action.help)
        if isinstance(action, argparse._SubParsersAction):
            for choice in action._choices_actions:
                choice.help = rest(choice.help)
            for sub in action.choices.values():
                _convert(sub)


def parser():
    """The command's parser, its texts as reST."""
    p = build_parser()
    _convert(p)
    return p
