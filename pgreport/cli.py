"""Command line: ``pgreport model`` prints the model summary.

Bad input gives a one-line message naming the field and exit code 2.
"""
from __future__ import annotations

import argparse
import ast
import sys
from collections.abc import Sequence

from .models import PlanetaryModel
from .parameters import ParameterError, load_set
from .summary import model_summary

EXIT_BAD_INPUT = 2


def _parse_assignment(text: str) -> tuple[str, object]:
    if "=" not in text:
        raise ParameterError(text, "expected NAME=VALUE")
    name, raw = text.split("=", 1)
    try:
        value = ast.literal_eval(raw)
    except (ValueError, SyntaxError):
        value = raw
    return name.strip(), value


def _build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="pgreport", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    model = sub.add_parser("model", help="print the assembled model's summary")
    model.add_argument("--set", dest="parameter_set", default="sun_hu_2003",
                       help="named parameter set (default: sun_hu_2003)")
    model.add_argument("overrides", nargs="*", metavar="NAME=VALUE",
                       help="parameter overrides in SI units, e.g. T_h=500 e_sp_a=2e-6")
    return parser


def _cmd_model(args: argparse.Namespace) -> int:
    params = load_set(args.parameter_set)
    changes = dict(_parse_assignment(a) for a in args.overrides)
    if changes:
        params = params.replace(**changes)
    print(model_summary(PlanetaryModel(params)))
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    args = _build_parser().parse_args(argv)
    try:
        if args.command == "model":
            return _cmd_model(args)
    except (ParameterError, ValueError, TypeError) as err:
        print(f"pgreport: error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0  # pragma: no cover


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
