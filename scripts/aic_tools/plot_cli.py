"""Command line of aic-plot. See `aic-plot --help` and docs/sweeps.md."""

import argparse
import os
import sys

from . import plot_compare, plot_sweep, plot_trace, yamlio
from .plotting import OutputError


def build_parser():
    parser = argparse.ArgumentParser(
        prog="aic-plot",
        description="Figures as PNG files: the paper's figures from one aic-sim trace, several "
        "traces overlaid, or a metric of a sweep's results.csv against one or two swept "
        "parameters.")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    trace = commands.add_parser(
        "trace", help="the paper's figures from one trace",
        description="Writes into DIR: " + ", ".join(f"{n}.png" for n in plot_trace.FIGURES) +
        ". The desired path, the ring, wall, plane or sphere, the true parameters and the torque "
        "limits are read from the scenario stored in the trace; a task in space (m = 3) gives its "
        "path as three projections and a 3-D view.")
    trace.add_argument("trace", metavar="TRACE.h5")
    trace.add_argument("-o", "--output", required=True, metavar="DIR", help="folder for the PNGs")
    trace.add_argument("--prefix", default="", help="prefix of the file names")
    trace.add_argument("--only", metavar="NAME[,NAME...]",
                       help="only these figures (" + ", ".join(plot_trace.FIGURES) + ")")
    trace.add_argument("--from", dest="start", type=float, metavar="T",
                       help="time window: leave out the samples before T s")
    trace.add_argument("--to", dest="end", type=float, metavar="T",
                       help="time window: leave out the samples after T s")
    trace.add_argument("--steady-from", type=float, metavar="T",
                       help="start of the steady-state insets of the errors and estimates "
                       "(default: the last quarter of what is shown)")
    trace.add_argument("--ylim", action="append", default=[], metavar="FIGURE=LOW,HIGH",
                       help="y-axis limits of a figure's panels (not of the insets), repeatable")
    trace.add_argument("--title", help="title of the figures (default: from the scenario)")
    trace.add_argument("--dpi", type=int, default=120)

    compare = commands.add_parser(
        "compare", help="several traces of one arm overlaid in the paper's figures",
        description="Writes into DIR: " + ", ".join(f"{n}.png" for n in plot_compare.FIGURES) +
        ", one colour and legend entry per trace. The traces must be of the same arm (model "
        "and dimensions); the desired path, environment, true parameters and torque limits "
        "are those of the first.")
    compare.add_argument("traces", nargs="+", metavar="TRACE.h5")
    compare.add_argument("--label", action="append", metavar="NAME",
                         help="legend entry of the next trace, in order (repeat once per "
                         "trace; default: the file names)")
    compare.add_argument("-o", "--output", required=True, metavar="DIR", help="folder for the PNGs")
    compare.add_argument("--prefix", default="", help="prefix of the file names")
    compare.add_argument("--only", metavar="NAME[,NAME...]",
                         help="only these figures (" + ", ".join(plot_compare.FIGURES) + ")")
    compare.add_argument("--from", dest="start", type=float, metavar="T",
                         help="time window: leave out the samples before T s, in every trace")
    compare.add_argument("--to", dest="end", type=float, metavar="T",
                         help="time window: leave out the samples after T s, in every trace")
    compare.add_argument("--steady-from", type=float, metavar="T",
                         help="start of the steady-state insets of the errors and estimates "
                         "(default: the last quarter of what is shown)")
    compare.add_argument("--ylim", action="append", default=[], metavar="FIGURE=LOW,HIGH",
                         help="y-axis limits of a figure's panels (not of the insets), "
                         "repeatable")
    compare.add_argument("--dpi", type=int, default=120)

    sweep = commands.add_parser(
        "sweep", help="a metric against swept parameters",
        description="One parameter (--x): a line per combination of the other swept columns "
        "(replicates: their median with a quartile band). Two (--x, --y): a heat map; the other "
        "swept columns must be fixed with --where. Runs that did not complete are red triangles "
        "at the top (grey cells with their status in a heat map), runs failing their verdict "
        "are ringed (outlined). Lengths are drawn in mm, fractions of the time in %, sample "
        "periods in ms.")
    sweep.add_argument("table", metavar="results.csv")
    sweep.add_argument("--metric", required=True, help="column to show, e.g. "
                       "rms_tracking_error_last_quarter")
    sweep.add_argument("--x", required=True, metavar="COLUMN", help="swept column on the x axis")
    sweep.add_argument("--y", metavar="COLUMN", help="second swept column: heat map")
    sweep.add_argument("--where", action="append", default=[], metavar="COLUMN=VALUE",
                       help="keep only runs with this value (repeatable)")
    sweep.add_argument("--log-x", action="store_true", help="logarithmic x axis (line plot)")
    sweep.add_argument("--log-metric", action="store_true", help="logarithmic metric axis or "
                       "colour scale")
    sweep.add_argument("-o", "--output", required=True, metavar="FILE.png")
    sweep.add_argument("--dpi", type=int, default=120)
    return parser


def parse_limits(texts, names):
    """{figure: (low, high)} of the --ylim FIGURE=LOW,HIGH options, checked."""
    limits = {}
    for text in texts:
        name, _, pair = text.partition("=")
        try:
            low, high = (float(v) for v in pair.split(","))
        except ValueError:
            raise plot_trace.TraceError(f"--ylim {text!r}: expected FIGURE=LOW,HIGH") from None
        if name not in names:
            raise plot_trace.TraceError(f"--ylim {text!r}: unknown figure {name!r} (expected "
                                        f"{', '.join(names)})")
        if not low < high:
            raise plot_trace.TraceError(f"--ylim {text!r}: LOW must be below HIGH")
        limits[name] = (low, high)
    return limits


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        if args.command == "compare":
            names = plot_compare.FIGURES
            if args.only:
                names = [name.strip() for name in args.only.split(",") if name.strip()]
                unknown = [name for name in names if name not in plot_compare.FIGURES]
                if unknown:
                    raise plot_trace.TraceError(
                        f"--only: unknown figure {unknown[0]!r} (expected "
                        f"{', '.join(plot_compare.FIGURES)})")
            options = {"start": args.start, "end": args.end, "steady_from": args.steady_from,
                       "limits": parse_limits(args.ylim, plot_compare.FIGURES)}
            for path in plot_compare.plot_compare(args.traces, args.output, args.label,
                                                  args.prefix, names, args.dpi, **options):
                print(path)
        elif args.command == "trace":
            figures = plot_trace.FIGURES
            if args.only:
                figures = [name.strip() for name in args.only.split(",") if name.strip()]
                unknown = [name for name in figures if name not in plot_trace.FIGURES]
                if unknown:
                    raise plot_trace.TraceError(
                        f"--only: unknown figure {unknown[0]!r} (expected "
                        f"{', '.join(plot_trace.FIGURES)})")
            if not os.path.isfile(args.trace):
                raise plot_trace.TraceError(f"{args.trace}: no such file")
            limits = parse_limits(args.ylim, plot_trace.FIGURES)
            options = {"start": args.start, "end": args.end, "steady_from": args.steady_from,
                       "limits": limits, "title": args.title}
            for path in plot_trace.plot_trace(args.trace, args.output, args.prefix, figures,
                                              args.dpi, **options):
                print(path)
        else:
            conditions = []
            for text in args.where:
                if "=" not in text:
                    raise plot_sweep.TableError(f"--where {text!r}: expected COLUMN=VALUE")
                conditions.append(tuple(text.split("=", 1)))
            if not args.output.endswith(".png"):
                raise plot_sweep.TableError(f"-o {args.output}: the file name must end in .png")
            print(plot_sweep.plot_table(args.table, args.output, args.metric, args.x, args.y,
                                        conditions, args.log_x, args.log_metric, args.dpi))
    except (plot_trace.TraceError, plot_sweep.TableError, yamlio.YamlError, OutputError) as error:
        sys.stderr.write(f"aic-plot: error: {error}\n")
        return 2
    return 0
