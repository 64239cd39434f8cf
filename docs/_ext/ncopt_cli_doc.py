"""``.. ncopt-cli::`` -- the command line reference, rendered from the parser itself.

Every command of ``ncopt.cli.build_parser()`` gets a section (anchor ``ncopt-<command>``)
with its description and its ``--help`` text, verbatim: the text is what the command
prints, never parsed as reST (a help string may contain ``*`` or ``|``), and a command
or option added to the parser appears here at the next build.
"""

from __future__ import annotations

import argparse

from docutils import nodes
from docutils.parsers.rst import Directive


def commands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    """The subcommands of a parser, by name, in the order ``--help`` lists them."""
    for action in parser._actions:  # argparse keeps its subparsers only here
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices.items())
    return {}


def _help(parser: argparse.ArgumentParser) -> str:
    """The ``--help`` text, wrapped at 88 columns whatever the terminal of the build."""
    import os

    saved = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "88"
    try:
        return parser.format_help().replace("\r", "")
    finally:
        if saved is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = saved


class NcoptCli(Directive):
    has_content = False

    def run(self):
        from ncopt.cli import build_parser

        parser = build_parser()
        out = [nodes.literal_block(text=_help(parser), language="none")]
        for name, sub in commands(parser).items():
            section = nodes.section(ids=[f"ncopt-{name}"], names=[f"ncopt {name}"])
            section += nodes.title(text=f"ncopt {name}")
            if sub.description:
                section += nodes.paragraph(text=sub.description)
            section += nodes.literal_block(text=_help(sub), language="none")
            out.append(section)
        return out


def setup(app):
    app.add_directive("ncopt-cli", NcoptCli)
    return {"parallel_read_safe": True}
