"""The ``jkrdem`` command line.

    jkrdem run in.file [-var NAME VALUE ...] [--threads N] [--quiet] [--debug] [--log FILE|none]
                       [--allow-write DIR ...]
    jkrdem check in.file [-var NAME VALUE ...]
    jkrdem -in in.file [...]          (LAMMPS style: the same as run)
    jkrdem validate [--out DIR] [--quick]
    jkrdem sweep in.file -var NAME V1 V2 ... [-var ...] [--workers N] [--scheduler ADDRESS]
    jkrdem calibrate (in.file | --template pulloff|heap|drum) --target NAME=VALUE [...]
    jkrdem --version

Exit status: 0 done; 2 an error in the script or the command line (one line on stderr, no
traceback; ``--debug`` adds it), or problems found by ``check``; 1 an internal error; 130
interrupted; 141 the screen output was a pipe that closed (``| head``). ``quit N`` in a script
ends with status N.

A script writes only inside the working folder, its own folder and the ``--allow-write``
folders (``io/confine.py``); ``--log FILE`` is the user's own choice and is not confined.
"""
from __future__ import annotations

import os
import re
import sys
import time
import traceback
from dataclasses import dataclass, field

USAGE = """\
usage: jkrdem run IN_FILE [-var NAME VALUE ...] [--threads N] [--np N] [--quiet] [--debug]
                  [--log FILE|none] [--allow-write DIR ...]
       mpiexec -n N jkrdem run IN_FILE [options]   (N MPI ranks; docs/parallel.md)
       jkrdem check IN_FILE [-var NAME VALUE ...] [--debug]
       jkrdem -in IN_FILE [options]     (LAMMPS style, the same as 'run')
       jkrdem validate|sweep|calibrate ...   (each has its own --help)
       jkrdem --version"""

HELP = USAGE + """

commands:
  run        run an input script (LIGGGHTS/LAMMPS syntax); every log line also goes to the
             log file (default log.jkrdem in the working directory)
  check      read and validate a script without running it: every problem is printed as
             'file:line: command: ...', then a summary; exit status 2 if there are any
  validate   run the physics validation cases, write an HTML report (docs/validate.md)
  sweep      run a script over the Cartesian product of -var values, in parallel (local
             processes or a dask cluster); results.csv/.parquet/.png, resumable (docs/sweep.md)
  calibrate  fit one or two parameters to measured targets (templates: pulloff, heap, drum),
             with seed-to-seed uncertainty and a response plot (docs/calibrate.md)

options:
  -var NAME V1 [V2 ...]  define NAME as an index variable (-v too); the script's own
                         definitions of NAME are ignored
  --threads N            use N threads (per MPI rank; default: what the machine has free)
  --np N                 run on N MPI ranks: starts mpiexec -n N (from the 'mpi' extra,
                         pip install 'jkrdem[mpi]') on this same command line
  --quiet                no screen output, no progress bar (-screen none too)
  --debug                show the traceback of an error
  --log FILE|none        the log file (-log too); 'none' writes none
  --allow-write DIR      let the script write in DIR and its sub-folders too (repeatable); by
                         default it writes only in the working folder and the script's folder
  -echo none|screen|log|both   echo the commands (default: log)
  --version              print the version"""

_NUMBER = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


class UsageError(Exception):
    """A malformed command line."""


@dataclass
class Options:
    command: str = "run"                 # run | check | version | help
    script: str | None = None
    variables: dict[str, list[str]] = field(default_factory=dict)
    threads: int | None = None
    ranks: int | None = None             # --np N
    quiet: bool = False
    debug: bool = False
    log: str | None = "log.jkrdem"
    echo: str | None = None
    allow_write: list[str] = field(default_factory=list)


def _is_option(word: str) -> bool:
    return word.startswith("-") and len(word) > 1 and not _NUMBER.match(word)


def parse_args(argv: list[str]) -> Options:
    opts = Options()
    if not argv:
        raise UsageError("no command given")
    i = 0
    if argv[0] in ("run", "check"):
        opts.command, i = argv[0], 1
    elif argv[0] in ("--version", "-version", "-V"):
        opts.command = "version"
        return opts
    elif argv[0] in ("-h", "--help", "-help", "help"):
        opts.command = "help"
        return opts

    def value(k: int, what: str) -> str:
        if k + 1 >= len(argv):
            raise UsageError(f"{argv[k]} needs {what}")
        return argv[k + 1]

    while i < len(argv):
        a = argv[i]
        if a in ("-var", "-v", "--var"):
            if i + 2 >= len(argv):
                raise UsageError(f"{a} needs a name and at least one value: {a} NAME VALUE ...")
            name, values, j = argv[i + 1], [argv[i + 2]], i + 3
            while j < len(argv) and not _is_option(argv[j]):
                values.append(argv[j])
                j += 1
            opts.variables[name] = values
            i = j
            continue
        if a in ("-in", "-i", "--in"):
            _set_script(opts, value(i, "the input script"))
            i += 2
        elif a == "--threads" or a.startswith("--threads="):
            text = a.split("=", 1)[1] if "=" in a else value(i, "a number of threads")
            try:
                opts.threads = int(text)
            except ValueError:
                raise UsageError(f"--threads needs a positive integer, got '{text}'") from None
            if opts.threads < 1:
                raise UsageError(f"--threads needs a positive integer, got '{text}'")
            i += 1 if "=" in a else 2
        elif a == "--np" or a.startswith("--np="):
            text = a.split("=", 1)[1] if "=" in a else value(i, "a number of MPI ranks")
            if not text.isdigit() or int(text) < 1:
                raise UsageError(f"--np needs a positive integer, got '{text}'")
            opts.ranks = int(text)
            i += 1 if "=" in a else 2
        elif a in ("--quiet", "-q"):
            opts.quiet = True
            i += 1
        elif a in ("-screen", "-sc"):
            if value(i, "'none'") != "none":
                raise UsageError(f"{a}: only '{a} none' is supported (screen output goes to the "
                                 "terminal otherwise)")
            opts.quiet = True
            i += 2
        elif a == "--debug":
            opts.debug = True
            i += 1
        elif a in ("--log", "-log", "-l") or a.startswith("--log="):
            opts.log = a.split("=", 1)[1] if "=" in a else value(i, "a file name or 'none'")
            i += 1 if "=" in a else 2
        elif a == "--allow-write" or a.startswith("--allow-write="):
            folder = a.split("=", 1)[1] if "=" in a else value(i, "a folder")
            if not os.path.isdir(folder):
                raise UsageError(f"--allow-write: '{folder}' is not a folder")
            opts.allow_write.append(folder)
            i += 1 if "=" in a else 2
        elif a in ("-echo", "-e"):
            style = value(i, "none, screen, log or both")
            if style not in ("none", "screen", "log", "both"):
                raise UsageError(f"{a} takes none, screen, log or both, got '{style}'")
            opts.echo = style
            i += 2
        elif a in ("--version", "-version"):
            opts.command = "version"
            return opts
        elif a in ("-h", "--help"):
            opts.command = "help"
            return opts
        elif _is_option(a):
            raise UsageError(f"unknown option '{a}'")
        else:
            _set_script(opts, a)
            i += 1
    if opts.script is None:
        raise UsageError("no input script given")
    return opts


def _set_script(opts: Options, path: str) -> None:
    if opts.script is not None:
        raise UsageError(f"more than one input script given: '{opts.script}' and '{path}'")
    opts.script = path


def _one_line(err) -> str:
    text = " ".join(str(err).split())
    return text if getattr(err, "location", None) is not None else f"jkrdem: {text}"


class _Session:
    """What a command made, so that an interrupt can say where it stopped."""
    sim = None


def _close(sim) -> None:
    for output_id in list(getattr(sim, "outputs", {})):
        try:
            sim.remove_output(output_id)
        except Exception:
            pass
    stream = sim.log_stream
    sim.log_stream = None
    if stream is not None and stream not in (sys.stdout, sys.stderr):
        stream.close()


def _policy(opts: Options):
    """Where the script may write: the working folder, the script's folder, --allow-write."""
    from .io.confine import WritePolicy
    here = os.path.dirname(os.path.abspath(opts.script))
    return WritePolicy([os.getcwd(), here, *opts.allow_write])


def _open_log(opts: Options, sim):
    from .core.errors import InputError
    from .io.logfile import LogFile
    if os.path.realpath(opts.log) == os.path.realpath(opts.script):
        raise InputError(f"the log file '{opts.log}' is the input script; give another --log")
    sim.write_policy.sweep(os.path.dirname(os.path.abspath(opts.log)))
    try:
        return LogFile(opts.log, step=lambda: sim.step)
    except OSError as exc:
        raise InputError(f"cannot open the log file '{opts.log}': {exc.strerror}") from None


def _run(opts: Options, session: _Session) -> int:
    from . import Simulation
    from .script import ScriptRunner
    sim = session.sim = Simulation(quiet=opts.quiet)
    sim.write_policy = _policy(opts)
    if opts.threads is not None:
        sim.threads = opts.threads
    runner = ScriptRunner(sim, opts.variables)
    if opts.echo is not None:
        runner.echo_screen = opts.echo in ("screen", "both")
        runner.echo_log = opts.echo in ("log", "both")
    if opts.log not in (None, "none") and sim.writes_output:
        sim.log_stream = _open_log(opts, sim)
    try:
        runner.run_file(opts.script)
    finally:
        _close(sim)
    return runner.quit_status or 0


def run_script(argv: list[str]):
    """Runs a script as ``jkrdem run ARGV`` would (its options, write confinement and log
    file) and returns ``(simulation, quit status)``, for the front ends built on the command
    line (each run of ``jkrdem sweep``). Errors are raised, not printed: a JkrdemError, an
    :class:`~jkrdem.core.errors.InputError` for a malformed ARGV."""
    from .core.errors import InputError
    try:
        opts = parse_args(["run", *argv])
    except UsageError as exc:
        raise InputError(f"jkrdem run: {exc}") from None
    session = _Session()
    status = _run(opts, session)
    return session.sim, status


def _check(opts: Options, session: _Session) -> int:
    from . import Simulation
    from .core.errors import JkrdemError
    from .script import ScriptRunner
    sim = session.sim = Simulation(quiet=True)
    sim.write_policy = _policy(opts)
    if opts.threads is not None:
        sim.threads = opts.threads
    runner = ScriptRunner(sim, opts.variables, check=True)
    try:
        runner.run_file(opts.script)
    except JkrdemError as err:           # the script itself cannot be read
        runner.errors.append(err)
    finally:
        _close(sim)
    for err in runner.errors:
        print(_one_line(err))
    n = len(runner.errors)
    more = (f" ({runner.cascaded} more that follow from them not shown)"
            if runner.cascaded else "")
    print(f"{n} problem{'s' * (n != 1)} found{more}" if n else "no problems found")
    return 2 if n else 0


def main(argv: list[str] | None = None) -> int:
    try:
        status = _main(argv)
        sys.stdout.flush()        # a closed pipe shows here, not in the interpreter's exit
        return status
    except BrokenPipeError:
        # `jkrdem --help | head -1`: the reader has what it wanted; stop as SIGPIPE would,
        # and keep the interpreter from flushing into the closed pipe again at exit
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except (OSError, ValueError):     # stdout replaced by something without a descriptor
            pass
        return 141


def _main(argv: list[str] | None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    from .tools import TOOLS
    if argv and argv[0] in TOOLS:
        return _tool(argv[0], argv[1:])
    try:
        opts = parse_args(argv)
    except UsageError as exc:
        print(f"jkrdem: {exc}\n{USAGE}", file=sys.stderr)
        return 2
    if opts.command == "help":
        print(HELP)
        return 0
    if opts.command == "version":
        from . import __version__
        print(f"jkrdem {__version__}")
        return 0
    if opts.ranks is not None and opts.ranks > 1:
        from .domain import launched_ranks
        if launched_ranks() <= 1:
            return _launch_ranks(opts.ranks, argv)
    session = _Session()
    try:
        from .core.errors import JkrdemError
        try:
            return _check(opts, session) if opts.command == "check" else _run(opts, session)
        except JkrdemError as err:
            if opts.debug:
                traceback.print_exc()
            if _speaks(session, err):
                print(_one_line(err), file=sys.stderr)
            _end_ranks(session, 2)
            return 2
    except BrokenPipeError:
        raise
    except KeyboardInterrupt:
        sim = session.sim
        where = f" at step {sim.step}" if sim is not None else ""
        print(f"jkrdem: interrupted{where}", file=sys.stderr)
        return 130
    except Exception as exc:
        status = _internal_error(exc, opts.debug, "jkrdem")
        _end_ranks(session, status)
        return status


def _launch_ranks(ranks: int, argv: list[str]) -> int:
    """``jkrdem run --np N ...``: the same command line under ``mpiexec -n N``; the mpiexec
    next to this Python first (the mpich wheel of the 'mpi' extra puts it there)."""
    import importlib.util
    import shutil
    import subprocess
    from .domain.comm import EXTRA_HINT
    here = os.path.dirname(sys.executable)
    mpiexec = next((p for p in (os.path.join(here, "mpiexec"), shutil.which("mpiexec"))
                    if p and os.access(p, os.X_OK)), None)
    if mpiexec is None or importlib.util.find_spec("mpi4py") is None:
        missing = "mpiexec" if mpiexec is None else "mpi4py"
        print(f"jkrdem: --np {ranks} needs MPI, but {missing} was not found: {EXTRA_HINT}",
              file=sys.stderr)
        return 2
    rest, skip = [], False
    for k, word in enumerate(argv):
        if skip:
            skip = False
        elif word == "--np":
            skip = True
        elif not word.startswith("--np="):
            rest.append(word)
    try:
        return subprocess.call([mpiexec, "-n", str(ranks), sys.executable, "-m", "jkrdem",
                                *rest])
    except KeyboardInterrupt:
        print("jkrdem: interrupted", file=sys.stderr)
        return 130


def _speaks(session: _Session, err) -> bool:
    """Over MPI a script mistake stops every rank at the same line: rank 0 says it. Another
    rank waits a moment first, and says it only if rank 0 did not end the run meanwhile (a
    mistake only that rank met, or a particle of its own leaving the box)."""
    sim = session.sim
    if sim is None or sim.writes_output:
        return True
    from .core.errors import InputError
    if isinstance(err, InputError):
        time.sleep(1.0)
    return True


def _end_ranks(session: _Session, status: int) -> None:
    """Over MPI, an error on one rank ends them all (as LAMMPS' error->one): the others may be
    waiting for it in a collective."""
    sim = session.sim
    comm = getattr(sim, "comm", None)
    if comm is not None:
        sys.stdout.flush()
        sys.stderr.flush()
        comm.Abort(status)


def _internal_error(exc: Exception, debug: bool, who: str) -> int:
    """An engine bug: its traceback with --debug, else one line; status 1."""
    if debug:
        traceback.print_exc()
    else:
        text = " ".join(f"{type(exc).__name__}: {exc}".split())
        print(f"{who}: internal error: {text} (run with --debug for the traceback)",
              file=sys.stderr)
    return 1


def _tool(name: str, argv: list[str]) -> int:
    """``jkrdem validate|sweep|calibrate ...``: the tool's own parser; its errors are one line
    on stderr (status 2) as the script commands' are."""
    from .core.errors import JkrdemError
    from .tools import main as tool_main
    try:
        return tool_main(name, argv)
    except JkrdemError as err:
        if "--debug" in argv:
            traceback.print_exc()
        print(_one_line(err), file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"jkrdem {name}: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:
        return _internal_error(exc, "--debug" in argv, f"jkrdem {name}")


if __name__ == "__main__":
    sys.exit(main())
