import argparse
import importlib
import sys

from ..errors import FapmuscleError

# verb -> module in this package
VERBS = {
    "info": "info",
    "sample-head": "sample_head",
    "pose": "pose",
    "bench": "benchmark",
    "rig": "rig",
    "bake": "bake",
    "export": "export",
    "render": "render",
    "demo": "demo",
    "say": "say",
    "align": "align",
    "arkit-shapes": "arkit_shapes",
    "arkit-check": "arkit_check",
    "arkit2fap": "arkit2fap",
    "fap2arkit": "fap2arkit",
    "realism": "realism",
    "calibrate": "calibrate",
}


EXIT_CANCELLED = 130  # the shell's code for a command stopped by Ctrl+C


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    parser = argparse.ArgumentParser(prog="fapmuscle", description="MPEG-4 FAP facial animation")
    sub = parser.add_subparsers(dest="verb", required=True)
    # Import only the verb asked for, so one verb's dependencies never break another.
    wanted = [argv[0]] if argv and argv[0] in VERBS else list(VERBS)
    modules = {}
    for verb in wanted:
        mod = importlib.import_module(f"{__package__}.{VERBS[verb]}")
        modules[verb] = mod
        p = sub.add_parser(verb, help=mod.__doc__.strip().splitlines()[0],
                           description=mod.__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
        mod.add_arguments(p)
    args = parser.parse_args(argv)
    try:
        return modules[args.verb].run(args) or 0
    except FapmuscleError as exc:
        print(f"fapmuscle {args.verb}: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"fapmuscle {args.verb}: cancelled; no output was written", file=sys.stderr)
        return EXIT_CANCELLED


if __name__ == "__main__":
    sys.exit(main())
