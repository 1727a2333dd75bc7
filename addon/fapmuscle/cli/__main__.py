import argparse
import importlib
import sys

from ..errors import FapmuscleError

# verb -> module in this package
VERBS = {
    "info": "info",
    "rig": "rig",
}


def main(argv=None):
    parser = argparse.ArgumentParser(prog="fapmuscle", description="MPEG-4 FAP facial animation")
    sub = parser.add_subparsers(dest="verb", required=True)
    modules = {}
    for verb, modname in VERBS.items():
        mod = importlib.import_module(f"{__package__}.{modname}")
        modules[verb] = mod
        p = sub.add_parser(verb, help=mod.__doc__.strip().splitlines()[0])
        mod.add_arguments(p)
    args = parser.parse_args(argv)
    try:
        return modules[args.verb].run(args) or 0
    except FapmuscleError as exc:
        print(f"fapmuscle {args.verb}: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
