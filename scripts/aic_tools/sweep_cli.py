"""Command line of aic-sweep. See `aic-sweep --help` and docs/sweeps.md."""

import argparse
import os
import sys
import time

from . import bisect as bisectmod
from . import engine, files, folder, plan as planmod, programs, table, yamlio
from . import slurm as slurmmod
from . import spec as specmod
from .errors import SweepError

EXIT_OK, EXIT_NOT_ALL_COMPLETED, EXIT_USAGE, EXIT_DISK_FULL, EXIT_INTERRUPTED = 0, 1, 2, 3, 130

DESCRIPTION = """\
Runs aic-sim over a grid, a zip or random samples of scenario settings, locally or as a Slurm
job array, and gathers the /summary metrics of every trace into OUT/results.csv.

exit codes: 0 every run completed; 1 the sweep finished but some runs did not complete
(diverged, failed, config_error, not_run); 2 bad usage or sweep definition (nothing run);
3 stopped because the disk is full (no run starts once a trace or a file of the sweep cannot
be written for lack of space; free space and rerun the same command to finish the sweep);
130 interrupted (state left resumable: rerun the same command)."""


def _key_value(text, option):
    if "=" not in text:
        raise specmod.SpecError(f"{option} {text!r}: expected KEY=VALUE")
    key, value = text.split("=", 1)
    return key.strip(), yamlio.loads(value, f"{option} {key.strip()}")


def _add_definition(parser):
    group = parser.add_argument_group("sweep definition (a file, the command line, or both)")
    group.add_argument("sweep", nargs="?", metavar="SWEEP.yaml",
                       help="sweep file (keys: base, set, combine, parameters)")
    group.add_argument("--base", metavar="SCENARIO.yaml", help="base scenario (replaces the "
                       "file's base)")
    group.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                       help="fixed setting for every run, VALUE as YAML (repeatable)")
    group.add_argument("--param", action="append", default=[], metavar="KEY=SPEC",
                       help="swept key; SPEC is YAML: a list of values, or {values: [...]}, "
                       "{range: {start, stop, num|step}}, {random: {...}}, with optional "
                       "broadcast (repeatable)")
    group.add_argument("--combine", choices=("product", "zip"),
                       help="how parameters combine (default: the file's, else product)")
    group.add_argument("--verdict", action="append", default=[], metavar="CRITERION=BOUND",
                       help="a verdict criterion of every run, e.g. max_saturation_fraction=0.05 "
                       "(the scenario's verdict keys; repeatable; adds to the file's verdict)")
    group.add_argument("--replicates", type=_positive, metavar="N",
                       help="N runs per point, sensors.seed = 1..N (replaces the file's "
                       "replicates); OUT/points.csv gives each point's median, quartiles, "
                       "min, max and fraction passing")
    parser.add_argument("-o", "--output", required=True, metavar="OUT",
                        help="sweep folder (created; reused to resume)")
    parser.add_argument("--aic-sim", metavar="PATH",
                        help="aic-sim binary (default: $AIC_SIM, else the one beside this "
                        "script or in its checkout's build/, else aic-sim on PATH); the "
                        "aic-batch of its build runs the points")
    parser.add_argument("--dry-run", action="store_true",
                        help="list the runs and exit without running or writing anything")
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress line")


def _default_jobs():
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def _positive(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {value}")
    return value


def _add_no_lockstep(parser):
    parser.add_argument("--no-lockstep", dest="lockstep", action="store_false",
                        help="run every point alone, one per thread (aic-batch --no-lockstep); "
                        "by default the points of one family (the same scenario but for its "
                        "numbers) run together in lockstep, several per core, each with the "
                        "files it has alone. For a wall time of each point's own, or to "
                        "compare the two schedules")


def build_parser():
    parser = argparse.ArgumentParser(
        prog="aic-sweep", description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    run = commands.add_parser("run", help="run the sweep on this machine",
                              description="Run every point as aic-sim would, -j at a time in one "
                              "aic-batch, into "
                              "OUT/runs/, and write OUT/results.csv.")
    _add_definition(run)
    run.add_argument("-j", "--jobs", type=_positive, default=_default_jobs(),
                     help="runs at a time (default: all cores, %(default)s here)")
    _add_no_lockstep(run)

    submit = commands.add_parser("slurm", help="submit the sweep as a Slurm job array",
                                 description="Plan the sweep here, write the batch scripts into "
                                 "OUT/slurm/ and submit them with sbatch: a job array for the "
                                 "runs and a job that writes OUT/results.csv after it.")
    _add_definition(submit)
    submit.add_argument("--tasks", type=_positive,
                        help="array tasks (default: one per run, at most "
                        f"{slurmmod.MAX_ARRAY_TASKS}); runs are split in contiguous chunks")
    submit.add_argument("--points-per-task", type=_positive,
                        help="runs per array task instead of --tasks (each task runs its chunk "
                        "in one aic-batch with --cpus-per-task threads)")
    submit.add_argument("--limit", type=_positive, default=16,
                        help="array tasks running at a time (sbatch --array=...%%LIMIT, "
                        "default %(default)s)")
    submit.add_argument("--cpus-per-task", type=_positive, default=1,
                        help="CPUs per task; a task runs that many points at a time")
    submit.add_argument("--job-name", default="aic-sweep")
    submit.add_argument("--partition")
    submit.add_argument("--account")
    submit.add_argument("--qos")
    submit.add_argument("--time", help="time limit per task, as sbatch --time")
    submit.add_argument("--mem", help="memory per task, as sbatch --mem")
    submit.add_argument("--sbatch-arg", action="append", metavar="ARG",
                        help="extra sbatch option for both jobs, e.g. --sbatch-arg=--exclusive")
    submit.add_argument("--no-submit", action="store_true",
                        help="plan and write the batch scripts, but do not call sbatch")
    submit.add_argument("--no-collect-job", action="store_true",
                        help="do not submit the job that writes results.csv after the array")
    submit.add_argument("--wait", action="store_true",
                        help="wait for the jobs to end (Ctrl-C cancels them), then write "
                        "results.csv here")

    bisect = commands.add_parser(
        "bisect", help="find the largest (or smallest) value of a key where the verdict holds",
        description="Bisection on one scenario key: each value tried runs the sweep "
        "definition (with its replicates) into OUT/steps/KEY=VALUE/; the verdict holds at a "
        "value when at least --pass-fraction of its runs pass. Prints the boundary with its "
        "bracket (last passing, first failing value) and writes OUT/boundary.json. Integer "
        "--low and --high (a delay in samples) bisect over integers, --grid over multiples "
        "of a step (a sample period over multiples of the time step).")
    _add_definition(bisect)
    bisect.add_argument("--key", required=True, help="the scenario key to bisect on")
    bisect.add_argument("--low", required=True, help="the range's low end (YAML number)")
    bisect.add_argument("--high", required=True, help="the range's high end (YAML number)")
    bisect.add_argument("--find", choices=("largest", "smallest"), default="largest",
                        help="largest: the verdict holds at --low and fails at --high (a "
                        "sample period, a delay, a payload); smallest: the reverse (a gain); "
                        "default %(default)s")
    bisect.add_argument("--tolerance", type=float,
                        help="stop when the bracket is this narrow (real-valued keys)")
    bisect.add_argument("--grid", type=float,
                        help="try multiples of this step only (e.g. simulation.time_step for "
                        "controller.sample_period)")
    bisect.add_argument("--pass-fraction", type=float, default=1.0,
                        help="fraction of a value's runs that must pass for the verdict to hold "
                        "there (default %(default)s)")
    bisect.add_argument("-j", "--jobs", type=_positive, default=_default_jobs(),
                        help="runs at a time (default: all cores, %(default)s here)")
    _add_no_lockstep(bisect)

    collect = commands.add_parser(
        "collect", help="write OUT/results.csv from the run folders, reading every trace")
    collect.add_argument("output", metavar="OUT", help="sweep folder")
    collect.add_argument("-q", "--quiet", action="store_true")

    task = commands.add_parser("task", help="run one array task's share (used by the batch "
                               "script)")
    task.add_argument("output", metavar="OUT", help="sweep folder")
    task.add_argument("--runs-file", required=True, help="the array's .runs file")
    task.add_argument("--task", type=int, required=True, help="task index, 0-based")
    task.add_argument("-j", "--jobs", type=_positive, default=1)
    task.add_argument("-q", "--quiet", action="store_true")
    return parser


def load_sweep(args):
    cli = {
        "cli_base": args.base,
        "cli_set": [_key_value(text, "--set") for text in args.set],
        "cli_params": [_key_value(text, "--param") for text in args.param],
        "cli_combine": args.combine,
        "cli_verdict": [_key_value(text, "--verdict") for text in args.verdict],
        "cli_replicates": args.replicates,
    }
    if args.sweep:
        if not os.path.isfile(args.sweep):
            raise specmod.SpecError(f"{args.sweep}: no such sweep file")
        return specmod.load(args.sweep, **cli)
    if not args.base:
        raise specmod.SpecError("give a sweep file, or --base with --param")
    return specmod.parse(None, "command line", os.getcwd(), **cli)


def print_dry_run(sweep, lengths, aic_sim, jobs):
    """Lists the runs and checks each with aic-sim's own loader (--print-config), as the run
    would; returns how many aic-sim rejects."""
    points = sweep.points()
    pairs = [planmod.point_pairs(sweep, point, lengths) for point in points]
    answers = programs.resolve_points(aic_sim, sweep.base, pairs, jobs)
    print(f"base: {sweep.base}")
    for key, value in sweep.fixed:
        print(f"set:  {key}={yamlio.flow(value)}")
    print(f"{len(points)} runs ({sweep.combine} of {', '.join(p.key for p in sweep.parameters)})")
    rejected = 0
    for i, (run_pairs, (code, _, error)) in enumerate(zip(pairs, answers)):
        swept = run_pairs[len(sweep.fixed):]
        print(f"{i:4d}  " + "  ".join(f"{k}={yamlio.flow(v)}" for k, v in swept))
        if code != 0:
            rejected += 1
            lines = (error.strip() or f"aic-sim exited with code {code}").splitlines()
            print(f"      rejected: {lines[0]}")
            for line in lines[1:]:
                print(f"        {line}")
    if rejected:
        print(f"{rejected} of {len(points)} runs rejected by aic-sim (they would be config "
              f"errors)")
    else:
        print(f"all {len(points)} runs accepted by aic-sim")
    return rejected


def _exit_code(counts):
    return EXIT_OK if counts["completed"] == sum(counts.values()) else EXIT_NOT_ALL_COMPLETED


def _report(out_dir, counts, quiet):
    if not quiet:
        sys.stderr.write(f"aic-sweep: {os.path.join(out_dir, 'results.csv')}: "
                         f"{table.describe_counts(counts)}\n")


def _plan_unless_dry_run(args, jobs, stop):
    """The plan of the sweep the arguments describe, or the exit code after a dry run."""
    sweep = load_sweep(args)
    aic_sim = programs.find_aic_sim(args.aic_sim)
    if args.dry_run:
        rejected = print_dry_run(sweep, planmod.check_base(sweep, aic_sim), aic_sim, jobs)
        return EXIT_USAGE if rejected else EXIT_OK
    plan = planmod.make_plan(sweep, aic_sim, args.output, jobs, stop)
    engine.record_rejected(args.output, plan, jobs)  # their config_error result.json
    return plan


def command_run(args, stop):
    plan = _plan_unless_dry_run(args, args.jobs, stop)
    if isinstance(plan, int):
        return plan
    out_dir = args.output
    outcome = engine.execute(out_dir, plan, range(len(plan["runs"])), args.jobs, stop,
                              args.quiet, lockstep=args.lockstep)
    counts = table.write_table(out_dir, plan)
    _report(out_dir, counts, args.quiet)
    if outcome.interrupted:
        sys.stderr.write("aic-sweep: interrupted; run the same command again to finish the "
                         "sweep (finished runs are kept)\n")
        return EXIT_INTERRUPTED
    if outcome.disk_full:
        sys.stderr.write(f"aic-sweep: stopped: {outcome.disk_full}; free space and run the "
                         f"same command again to finish the sweep (finished runs are kept)\n")
        return EXIT_DISK_FULL
    return _exit_code(counts)


def command_slurm(args, stop):
    plan = _plan_unless_dry_run(args, _default_jobs(), stop)
    if isinstance(plan, int):
        return plan
    out_dir = args.output
    revision = engine.plan_revision(plan)  # a run of another build is to do again
    pending = [run["index"] for run in plan["runs"]
               if run["config_error"] is None and not folder.is_done(out_dir, run, revision)]
    if not pending:
        counts = table.write_table(out_dir, plan)
        sys.stderr.write("aic-sweep: every run already has a result; nothing to submit\n")
        _report(out_dir, counts, args.quiet)
        return _exit_code(counts)
    number, array_script, tasks = slurmmod.write_scripts(out_dir, plan, pending, args)
    if args.no_submit:
        print(array_script)
        return EXIT_OK
    since = time.time()
    array_job = slurmmod.sbatch(array_script)
    job_ids = [array_job]
    entry = {"submission": number, "array_job": array_job, "tasks": tasks,
             "runs": len(pending), "submitted_utc": files.utc_now()}
    if not args.no_collect_job:
        collect_script = slurmmod.write_collect_script(out_dir, number, array_job, args)
        entry["collect_job"] = slurmmod.sbatch(collect_script)
        job_ids.append(entry["collect_job"])
    slurmmod.record_jobs(out_dir, entry)
    print(f"submitted {len(pending)} runs as job array {array_job} ({tasks} tasks, at most "
          f"{min(args.limit, tasks)} at a time)"
          + (f"; results.csv by job {entry['collect_job']}" if "collect_job" in entry else ""))
    if not args.wait:
        return EXIT_OK
    if not slurmmod.wait(out_dir, plan, job_ids, pending, since, stop, args.quiet):
        return EXIT_INTERRUPTED
    counts = table.write_table(out_dir, plan)
    _report(out_dir, counts, args.quiet)
    return _exit_code(counts)


def command_bisect(args, stop):
    if args.dry_run:
        raise specmod.SpecError("--dry-run: bisect chooses its values as it goes; check the "
                                "definition with aic-sweep run --dry-run --param KEY=[LOW, HIGH]")
    if args.param and any(key == args.key for key, _ in
                          (_key_value(t, "--param") for t in args.param)):
        raise specmod.SpecError(f"--param {args.key}: the key bisected on must not also be "
                                f"swept")
    if not 0 < args.pass_fraction <= 1:
        raise specmod.SpecError(f"--pass-fraction {args.pass_fraction}: must be in (0, 1]")
    low = yamlio.loads(args.low, "--low")
    high = yamlio.loads(args.high, "--high")
    for name, value in (("--low", low), ("--high", high)):
        if not isinstance(value, (int, float)) or isinstance(value, bool):
            raise specmod.SpecError(f"{name} {value!r}: expected a number")
    search = bisectmod.Search(low, high, args.tolerance, args.grid)
    args.param = list(args.param) + [f"{args.key}=[{low!r}]"]
    load_sweep(args)  # the definition as a whole is checked before anything runs
    aic_sim = programs.find_aic_sim(args.aic_sim)
    original = list(args.param)

    def sweep_for(value):
        args.param = original[:-1] + [f"{args.key}=[{value!r}]"]
        return load_sweep(args)

    os.makedirs(args.output, exist_ok=True)
    try:
        result = bisectmod.run(sweep_for, args.key, search, args.find, args.pass_fraction,
                               aic_sim, args.output, args.jobs, stop, args.quiet,
                               lockstep=args.lockstep)
    except bisectmod.Interrupted:
        sys.stderr.write("aic-sweep: interrupted; run the same command again to go on (the "
                         "runs done are kept)\n")
        return EXIT_INTERRUPTED
    bisectmod.write(args.output, result)
    print(bisectmod.describe(result))
    print(f"written to {os.path.join(args.output, 'boundary.json')}")
    return EXIT_OK if result["found"] else EXIT_NOT_ALL_COMPLETED


def command_collect(args, stop):
    plan = folder.load_plan(args.output)
    counts = table.write_table(args.output, plan, from_traces=True)
    _report(args.output, counts, args.quiet)
    return _exit_code(counts)


def command_task(args, stop):
    plan = folder.load_plan(args.output)
    listing = files.read_json(args.runs_file)
    if not isinstance(listing, dict) or "runs" not in listing or "tasks" not in listing:
        raise SweepError(f"{args.runs_file}: not a runs file of aic-sweep")
    if not 0 <= args.task < listing["tasks"]:
        raise SweepError(f"--task {args.task}: outside 0..{listing['tasks'] - 1}")
    mine = slurmmod.chunk(listing["runs"], listing["tasks"], args.task)
    names = ", ".join(plan["runs"][i]["name"] for i in mine)
    print(f"task {args.task} of {listing['tasks']} on {os.uname().nodename}: runs {names}",
          flush=True)
    outcome = engine.execute(args.output, plan, mine, args.jobs, stop, quiet=True)
    for i in mine:
        run = plan["runs"][i]
        result = folder.read_result(args.output, run)
        print(f"{run['name']}: {result['status'] if result else 'not_run'}", flush=True)
    if outcome.interrupted:
        return EXIT_INTERRUPTED
    if outcome.disk_full:
        print(f"stopped: {outcome.disk_full}", flush=True)
        return EXIT_DISK_FULL
    return EXIT_OK


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    handlers = {"run": command_run, "slurm": command_slurm, "collect": command_collect,
                "task": command_task, "bisect": command_bisect}
    with engine.StopRequest() as stop:
        try:
            return handlers[args.command](args, stop)
        except (specmod.SpecError, SweepError, yamlio.YamlError) as error:
            sys.stderr.write(f"aic-sweep: error: {error}\n")
            return EXIT_USAGE
        except KeyboardInterrupt:
            sys.stderr.write("aic-sweep: interrupted before any run started\n")
            return EXIT_INTERRUPTED
        except OSError as error:
            if not files.is_disk_full(error):
                raise
            # atomic_write leaves the previous file in place: results.csv is never half written.
            sys.stderr.write(f"aic-sweep: error: cannot write {error.filename or 'a file'}: "
                             f"{error.strerror.lower()}; the previous version of each file is "
                             f"unchanged; free space and run the same command again\n")
            return EXIT_DISK_FULL
        except BrokenPipeError:
            return EXIT_OK
