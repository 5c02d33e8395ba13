"""bench/bench_out.py - where a bench script's table NAME.md goes: the
tracked bench/NAME.md only when asked (--update, or UPDATE=1 in the
environment, e.g. `make bench-peers UPDATE=1`); otherwise
$BENCH_OUT_DIR/NAME.md (default /tmp/isosurf-bench), so a run leaves the
checkout as it was. bench_out.sh is the same rule for the shell scripts."""
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def add_arguments(parser, name):
    """--out FILE.md and --update, with the default described above."""
    parser.add_argument("--out", default=None,
                        help=f"the table (default: bench/{name}.md with --update, "
                             f"else $BENCH_OUT_DIR/{name}.md, /tmp/isosurf-bench)")
    parser.add_argument("--update", action="store_true",
                        default=os.environ.get("UPDATE") == "1",
                        help=f"write the tracked bench/{name}.md")


def table_path(args, name):
    if args.out:
        return args.out
    if args.update:
        return os.path.join(HERE, name + ".md")
    folder = os.environ.get("BENCH_OUT_DIR", "/tmp/isosurf-bench")
    os.makedirs(folder, exist_ok=True)
    return os.path.join(folder, name + ".md")
