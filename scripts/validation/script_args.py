"""script_args.py — the command line shared by the validation scripts that read several run folders
(mean_stress.py, wall_mode.py, energy_budget.py, tie_energy.py): the run folders, --markdown, and each script's
own options.

Built on argparse, so a bad option or value exits with status 2 and a message that names it and the usage,
as the code's own command line does (DESIGN.md, exit codes); --help prints the script's docstring.
"""
import argparse
import sys


def floats(text):
    """A comma-separated list of numbers, e.g. "0.3,1,2" (argparse names the option when one is not a number)."""
    return [float(v) for v in text.split(",")]


def parser(prog, doc, run_metavar):
    """An ArgumentParser with one or more positional run folders (`runs`) and the --markdown flag."""
    ap = argparse.ArgumentParser(prog=prog, description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", metavar=run_metavar, help="a detfrac run's output folder")
    ap.add_argument("--markdown", action="store_true", help="print a markdown table")
    return ap


def refuse(message):
    """Bad input found after parsing (a missing file, a missing field): the message on stderr, status 2."""
    print(message, file=sys.stderr)
    sys.exit(2)
