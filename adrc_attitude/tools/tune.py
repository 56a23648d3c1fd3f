# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``tune``: gains for one controller on one phase, found by Optuna on the batch simulator.

    tune config/phase1_attitude_setting.yaml --controller ladrc --trials 40
    tune PHASE --controller pid --workers 2 --out config/tuned/phase1_attitude_setting.pid.yaml
    tune PHASE --controller enhanced --storage postgresql://user@db/tuning --study bench-a

The study is multi-objective NSGA-II: the objectives of :mod:`adrc_attitude.sim.tuning`
pull against each other, the Pareto front keeps the evidence for the ordered choice
(:func:`adrc_attitude.sim.tuning.choose`), and a generation's trials run together in one
lockstep batch. Candidates that break a parameter rule fail every run. Studies live in an
Optuna RDB storage: SQLite in ``runs/tune/<study>/study.db`` by default, or any SQLAlchemy
URL shared by several machines. The study stops at ``--trials`` complete trials however many
workers share it; the same command resumes it. The output is a gains file (a controller
section, laid over the phase file); no input file is ever changed."""
import argparse
import hashlib
import json
import multiprocessing
import os
import pathlib
import signal
import sys
import time
import warnings

from adrc_attitude.cli import add_gains_argument, parse_overrides
from adrc_attitude.core.config import CONTROLLER_TYPES
from adrc_attitude.core.errors import ParameterError
from adrc_attitude.sim.phase import PhaseFileError, layered, load_phase
from adrc_attitude.sim.simulation import with_actuator, with_controller
from adrc_attitude.sim import tuning
from adrc_attitude.sim.scoring import json_safe
from adrc_attitude.base.compiled import set_threads

HEARTBEAT_S = 10
GRACE_S = 60
_STOP = []          # set by the first Ctrl-C: finish the trials in flight, then stop


def _on_interrupt(signum, frame):
    """The first interrupt lets the batch in flight finish and be told (no trial is left
    half-written in the storage); a second one aborts at once."""
    if _STOP:
        raise KeyboardInterrupt
    _STOP.append(True)
    print("\ntune: interrupted; finishing the trials in flight (interrupt again to abort)",
          file=sys.stderr, flush=True)


class TuneError(Exception):
    """A problem with the command line or the storage: one line, exit 2."""


def build_parser():
    p = argparse.ArgumentParser(prog="tune", description=__doc__.split("\n\n")[0])
    p.add_argument("phase_file", help="a phase parameter file (config/*.yaml)")
    p.add_argument("--controller", required=True, metavar="C",
                   help=f"controller to tune: {', '.join(CONTROLLER_TYPES)}")
    p.add_argument("--trials", type=int, default=40, metavar="N",
                   help="complete trials the study ends with (default 40)")
    p.add_argument("--seed", type=int, default=0, metavar="S",
                   help="seed of the sampler and of the scenario design (default 0)")
    p.add_argument("--storage", metavar="URL",
                   help="Optuna RDB storage URL (default sqlite in the run folder)")
    p.add_argument("--study", metavar="NAME",
                   help="study name (default <phase>-<controller>-s<seed>)")
    p.add_argument("--workers", type=int, default=1, metavar="N",
                   help="worker processes on this machine sharing the study (default 1)")
    p.add_argument("--out", metavar="FILE",
                   help="tuned phase file (default runs/tune/<study>/<phase>.<C>.yaml)")
    p.add_argument("--force", action="store_true", help="overwrite an existing --out")
    p.add_argument("--population", type=int, default=10, metavar="P",
                   help="NSGA-II population: trials a worker evaluates in one batch")
    p.add_argument("--nominal", type=int, default=8, metavar="N",
                   help="nominal runs in the design (noise seeds)")
    p.add_argument("--mild", type=int, default=16, metavar="N",
                   help="runs drawn from the campaign's mild joint design")
    p.add_argument("--set", action="append", metavar="NAME=VALUE",
                   help="fix a controller parameter for the study (repeatable; not searched, "
                        "written to the tuned file)")
    p.add_argument("--wide", type=int, default=0, metavar="N",
                   help="runs drawn from the campaign's wide joint design: robustness, an "
                        "objective after the acceptance (default 0)")
    p.add_argument("--max-switching", type=float, default=None, metavar="X",
                   help="choose among the trials whose nominal runs switch at most X "
                        "times a second (if any does), ahead of the wide runs")
    p.add_argument("--min-wide", type=float, default=None, metavar="P",
                   help="then among those that pass at least this share of the wide runs "
                        "(if any does; default: the highest share)")
    p.add_argument("--max-ss", type=float, default=None, metavar="DEG",
                   help="a nominal run passes only with its worst steady-state error at "
                        "most DEG as well: a margin to the phase's band (default: the band "
                        "alone)")
    p.add_argument("--held-out", type=int, default=48, metavar="N",
                   help="runs of the held-out design (half nominal, half mild; and as many "
                        "wide runs as --wide)")
    p.add_argument("--actuator", choices=("torque", "relay"), default=None,
                   help="tune for this actuator (relay: the plant's on/off actuator and the "
                        "controller's relay output; default: the file's)")
    add_gains_argument(p, "the phase file's own gains: the search starts from them")
    p.add_argument("--timing", metavar="FILE.json",
                   help="every run under a timeline drawn from this timing model (the "
                        "`timing` tool writes one from live recordings), in the node's loop, "
                        "instead of the design's late factor")
    p.add_argument("--run-dir", default="runs/tune", metavar="DIR",
                   help="folder of the default storage and output (default runs/tune)")
    p.add_argument("--quiet", action="store_true", help="no progress line")
    return p


def _check(args):
    if args.controller not in CONTROLLER_TYPES:
        raise TuneError(f"unknown controller {args.controller!r}: "
                        f"one of {', '.join(CONTROLLER_TYPES)}")
    for name in ("trials", "workers", "population", "nominal"):
        if getattr(args, name) < 1:
            raise TuneError(f"--{name} must be at least 1, got {getattr(args, name)}")
    if args.mild < 0 or args.wide < 0 or args.held_out < 2:
        raise TuneError("--mild and --wide must be >= 0 and --held-out >= 2")
    if args.max_switching is not None and not args.max_switching > 0:
        raise TuneError(f"--max-switching must be > 0, got {args.max_switching}")
    if args.min_wide is not None and not 0.0 <= args.min_wide <= 1.0:
        raise TuneError(f"--min-wide must be in [0, 1], got {args.min_wide}")
    if args.max_ss is not None and not args.max_ss > 0:
        raise TuneError(f"--max-ss must be > 0 deg, got {args.max_ss}")


def _settings(args, phase_text: str, timing_text: str = "", fixed=None):
    """What a study is: resuming it with other settings would mix two designs. The phase
    file counts by its values, so a comment edited in it does not orphan its studies."""
    import yaml
    values = json.dumps(yaml.safe_load(phase_text), sort_keys=True)
    return {"phase_sha256": hashlib.sha256(values.encode()).hexdigest(),
            "timing_sha256": hashlib.sha256(timing_text.encode()).hexdigest()
            if timing_text else None,
            "controller": args.controller, "actuator": args.actuator,
            "seed": args.seed, "nominal": args.nominal,
            "mild": args.mild, "wide": args.wide, "population": args.population,
            "fixed": dict(sorted((fixed or {}).items())),
            # a margin changes the objective, so it is part of what the study is (absent
            # without one, so a study without a margin keeps its settings)
            **({"max_ss": args.max_ss} if args.max_ss is not None else {})}


SCHEMA_TRIES = 20          # workers creating one server's schema at once: retry this often
SETTINGS_WAIT_S = 30.0     # how long a worker waits for the study's creator to describe it


def _storage(url):
    import optuna
    import sqlalchemy.exc
    # heartbeats are Optuna-experimental, and meant for study.optimize; this tool records
    # them itself around each batch (work), which is what they are for
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    warnings.filterwarnings("ignore", message="Heartbeat of storage")
    for attempt in range(SCHEMA_TRIES):
        try:
            return optuna.storages.RDBStorage(url, heartbeat_interval=HEARTBEAT_S,
                                              grace_period=GRACE_S)
        except (sqlalchemy.exc.IntegrityError, sqlalchemy.exc.ProgrammingError) as exc:
            # two workers creating Optuna's tables on a fresh server at once: the second's
            # CREATE waits for the first's transaction, then fails on the catalogue's unique
            # keys (PostgreSQL: "pg_type_typname_nsp_index"). The tables exist by then.
            if attempt + 1 == SCHEMA_TRIES:
                raise TuneError(f"cannot open storage {url!r}: {_first_line(exc)}") from None
            time.sleep(0.1 * (attempt + 1))
        except Exception as exc:            # SQLAlchemy's errors name the URL's problem
            raise TuneError(f"cannot open storage {url!r}: {_first_line(exc)}") from None


def _first_line(exc):
    return str(exc).splitlines()[0] if str(exc) else type(exc).__name__


def _open_study(url, name, settings, population, seed, start=None):
    """Create the study, or join it. Only the worker that created it (or resumes one that
    was never described) stores the settings and enqueues the start trial; a worker that
    joins waits for them, so workers started at the same instant agree on one study."""
    import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = _storage(url)
    sampler = optuna.samplers.NSGAIISampler(population_size=population, seed=seed)
    kw = dict(storage=storage, study_name=name, sampler=sampler)
    try:
        try:
            study = optuna.create_study(directions=["minimize"] * len(tuning.OBJECTIVES),
                                        **kw)
            created = True
        except optuna.exceptions.DuplicatedStudyError:
            study = optuna.load_study(**kw)
            created = False
    except Exception as exc:
        raise TuneError(f"cannot open study {name!r} in {url!r}: {_first_line(exc)}") from None
    stored = None if created else _wait_for_settings(study)
    if stored is None:
        if start:     # the phase's own gains, clipped into the ranges, are the first trial
            study.enqueue_trial(start, user_attrs={"start": "the phase file's gains, "
                                                            "clipped into the ranges"})
        study.set_user_attr("settings", settings)     # last: a joining worker waits for it
    elif stored != settings:
        diff = sorted(k for k in settings if stored.get(k) != settings[k])
        raise TuneError(f"study {name!r} was made with other settings ({', '.join(diff)}); "
                        "pass another --study or the same settings")
    return study


def _wait_for_settings(study):
    """The settings the study's creator stored, waited for up to ``SETTINGS_WAIT_S``; None
    if it never stored them (a creator that died before: this worker takes over)."""
    deadline = time.monotonic() + SETTINGS_WAIT_S
    while True:
        stored = study.user_attrs.get("settings")
        if stored is not None or time.monotonic() > deadline:
            return stored
        time.sleep(0.2)


def _alive(study):
    from optuna.trial import TrialState
    return study.get_trials(deepcopy=False, states=(TrialState.COMPLETE, TrialState.RUNNING,
                                                    TrialState.WAITING))


def _phase(phase_file, controller, actuator, fixed=None, gains=None):
    phase = with_controller(load_phase(phase_file, gains), controller, **(fixed or {}))
    return with_actuator(phase, actuator) if actuator else phase


def work(url, name, settings, phase_file, controller, target, population, seed, nominal,
         mild, timing=None, actuator=None, quiet=True, worker=0, threads=None, wide=0,
         max_switching=None, min_wide=None, fixed=None, gains=None, max_ss=None):
    """One worker: ask up to a population of trials, evaluate them in one batch, tell,
    until the study holds ``target`` complete trials. Returns the trials it evaluated.
    ``threads``: the batch kernels' threads in this worker (default: every core)."""
    import optuna
    if threads is not None:
        set_threads(threads)
    from optuna.trial import TrialState
    study = _open_study(url, name, settings, population, seed + worker)
    storage = study._storage
    phase = _phase(phase_file, controller, actuator, fixed, gains)
    ranges = _space(phase, controller, fixed)
    # the design's plants and ticks do not depend on the candidates: built once
    runs = tuning.prepare(phase, tuning.design(nominal, mild, seed, wide),
                          _timing_model(timing))
    done = []
    t0 = time.monotonic()
    while not _STOP:
        optuna.storages.fail_stale_trials(study)
        batch = []
        try:
            finished = _generation(study, storage, phase, runs, ranges, target, population,
                                   batch, done, max_ss)
        except BaseException:           # an interrupt or a crash: nothing left RUNNING
            for t, _c in batch:
                if t.number not in done:
                    study.tell(t, state=TrialState.FAIL)
            raise
        if finished:
            break
        if not quiet:
            _progress(study, target, time.monotonic() - t0, max_switching, min_wide)
    if not quiet:
        print(file=sys.stderr)
    return done


def _generation(study, storage, phase, runs, ranges, target, population, batch, done,
                max_ss=None):
    """Ask up to ``population`` trials into ``batch``, evaluate them in one batch, tell
    them (their numbers go to ``done``). True when the study has its trials."""
    from optuna.trial import TrialState
    while len(batch) < population and not _STOP:
        if len(_alive(study)) >= target:
            break
        trial = study.ask()
        ahead = [t for t in _alive(study) if t.number <= trial.number]
        if len(ahead) > target:          # another worker asked the last one first
            study.tell(trial, state=TrialState.FAIL)
            break
        storage.record_heartbeat(trial._trial_id)
        batch.append((trial, None))
        vals = {k: trial.suggest_float(k, lo, hi, log=log)
                for k, (lo, hi, log) in ranges.items()}
        try:
            batch[-1] = (trial, tuning.candidate(phase, vals))
        except ParameterError as exc:
            trial.set_user_attr("invalid", str(exc))
    if not batch:
        return True
    good = [(t, c) for t, c in batch if c is not None]

    def beat(*_):
        for t, _c in batch:
            storage.record_heartbeat(t._trial_id)
    evals = tuning.evaluate(phase, [c for _, c in good], runs, beat,
                            max_ss=max_ss) if good else []
    by_trial = {t.number: e for (t, _c), e in zip(good, evals)}
    for t, _c in batch:
        e = by_trial.get(t.number)
        if e is None:                      # broke a rule: fails every run
            values = (1.0, 1.0, 1e6, 1e6, 1e6)
        else:
            t.set_user_attr("evaluation", e.__dict__)
            values = e.objectives()
        t.set_user_attr("worker", f"{os.uname().nodename}:{os.getpid()}")
        study.tell(t, values)
        done.append(t.number)
    return False


def _settle(study):
    """Wait until no trial of the study is running (another machine's last batch), failing
    the stale ones as Optuna's heartbeat rule allows; bounded by the heartbeat's grace."""
    from optuna.trial import TrialState
    import optuna
    deadline = time.monotonic() + GRACE_S + 2 * HEARTBEAT_S
    while time.monotonic() < deadline:
        optuna.storages.fail_stale_trials(study)
        if not study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
            return
        time.sleep(0.5)


def _by_worker(study):
    """Complete trials per worker (host:pid) that evaluated them."""
    from optuna.trial import TrialState
    out = {}
    for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)):
        w = t.user_attrs.get("worker", "?")
        out[w] = out.get(w, 0) + 1
    return out


def evaluated(study):
    """``[(trial, Evaluation)]`` of the study's complete, valid trials."""
    from optuna.trial import TrialState
    out = []
    for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)):
        e = t.user_attrs.get("evaluation")
        if e is not None:
            out.append((t, tuning.Evaluation(**e)))
    return out


def _space(phase, controller, fixed):
    """The search ranges, less the parameters ``--set`` fixes."""
    return {k: v for k, v in tuning.space(phase, controller).items() if k not in (fixed or {})}


def _progress(study, target, elapsed, max_switching=None, min_wide=None):
    from optuna.trial import TrialState
    n = len(study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)))
    width = 30
    bar = "#" * int(width * min(n, target) / target)
    ev = evaluated(study)
    best = ""
    if ev:
        t, e = tuning.choose(ev, max_switching, min_wide)
        best = (f"  best #{t.number}: pass {100 * e.pass_share:.0f} %, "
                + (f"wide {100 * e.wide_pass_share:.0f} %, " if e.wide_runs else "")
                + f"{e.switching_over_floor:.1f}x floor, effort {e.effort_u_s:.2f}, "
                f"settle {e.settle_s:.2f} s")
    end = "\r" if sys.stderr.isatty() else "\n"
    print(f"tune [{bar:<{width}}] {n}/{target} trials, {elapsed:.0f} s{best}", end=end,
          file=sys.stderr, flush=True)


def _timing_model(path):
    if path is None:
        return None
    from adrc_attitude.sim.timing import TimingModel
    try:
        return TimingModel.from_json(path)
    except (OSError, ValueError, TypeError, KeyError) as exc:
        raise TuneError(f"--timing {path}: not a timing model ({exc})") from None


def _worker_entry(kw):
    signal.signal(signal.SIGINT, _on_interrupt)
    try:
        work(**kw)
    except KeyboardInterrupt:
        pass


def _out_path(args, phase_path, run_dir):
    """The tuned file's path, refused where it is the input or exists without ``--force``."""
    stem = phase_path.stem
    out = pathlib.Path(args.out) if args.out else run_dir / f"{stem}.{args.controller}.yaml"
    if out.exists() and out.resolve() == phase_path.resolve():
        raise TuneError(f"--out {out} is the input phase file; it is never changed")
    if out.exists() and args.gains and out.resolve() == pathlib.Path(args.gains).resolve():
        raise TuneError(f"--out {out} is the input gains file; it is never changed")
    if out.exists() and not args.force:
        raise TuneError(f"--out {out} exists; pass --force to overwrite it")
    if not out.parent.is_dir() and out.parent.exists():
        raise TuneError(f"--out {out}: {out.parent} is not a folder")
    return out


def _run_workers(kw, workers, quiet):
    """This process's worker and ``workers - 1`` spawned ones, until the study is done or
    interrupted (then ``_STOP`` is set)."""
    signal.signal(signal.SIGINT, _on_interrupt)
    ctx = multiprocessing.get_context("spawn")
    procs = [ctx.Process(target=_worker_entry, args=({**kw, "worker": w},))
             for w in range(1, workers)]
    for p in procs:
        p.start()
    try:
        work(**kw, quiet=quiet, worker=0)
    except KeyboardInterrupt:
        _STOP.append(True)
    for p in procs:
        p.join()


def _header(args, phase_path, name, best, e, held):
    """The tuned file's header: the command, the study, the chosen trial's figures."""
    return [
        f"Tuned by: tune {phase_path}" + (f" --gains {args.gains}" if args.gains else "")
        + f" --controller {args.controller} --trials {args.trials} "
        f"--seed {args.seed}" + (f" --actuator {args.actuator}" if args.actuator else "")
        + (f" --timing {args.timing}" if args.timing else "")
        + "".join(f" --set {s}" for s in args.set or ())
        + (f" --wide {args.wide}" if args.wide else "")
        + (f" --max-switching {args.max_switching:g}" if args.max_switching else "")
        + (f" --min-wide {args.min_wide:g}" if args.min_wide is not None else "")
        + (f" --max-ss {args.max_ss:g}" if args.max_ss is not None else ""),
        f"study {name!r} (NSGA-II, population {args.population}), {args.trials} complete "
        f"trials, chosen trial #{best.number}",
        f"design: {args.nominal} nominal + {args.mild} mild-joint runs"
        + (f" + {args.wide} wide-joint runs" if args.wide else "")
        + (f", controller ticks from the timing model {args.timing}" if args.timing else "")
        + "; objectives of "
        f"the chosen trial: pass {e.pass_share:.3f}"
        + (f", wide pass {e.wide_pass_share:.3f}" if e.wide_runs else "")
        + f", switching {e.switches_per_s:.2f} /s "
        f"({e.switching_over_floor:.2f}x floor; nominal {e.nominal_switches_per_s:.2f} /s), "
        f"effort {e.effort_u_s:.3f}, settle {e.settle_s:.3f} s",
        f"held-out design ({held.runs + held.wide_runs} runs, other seeds and draws): pass "
        f"{held.pass_share:.3f}"
        + (f", wide pass {held.wide_pass_share:.3f}" if held.wide_runs else "")
        + f", switching {held.switches_per_s:.2f} /s (nominal "
        f"{held.nominal_switches_per_s:.2f} /s), settle {held.settle_s:.3f} s",
        "",
    ]


def main(argv=None):
    args = build_parser().parse_args(argv)
    _check(args)
    phase_path = pathlib.Path(args.phase_file)
    if not phase_path.is_file():
        raise PhaseFileError(f"{phase_path}: no such phase file")
    fixed = parse_overrides(args.set)
    phase = _phase(phase_path, args.controller, args.actuator, fixed, args.gains)
    stem = phase_path.stem
    name = args.study or (f"{stem}-{args.controller}"
                          + (f"-{args.actuator}" if args.actuator else "") + f"-s{args.seed}")
    run_dir = pathlib.Path(args.run_dir) / name
    out = _out_path(args, phase_path, run_dir)
    url = args.storage
    if url is None:
        run_dir.mkdir(parents=True, exist_ok=True)
        url = f"sqlite:///{(run_dir / 'study.db').resolve()}"
    model = _timing_model(args.timing)                          # fails early
    import yaml
    settings = _settings(args, yaml.safe_dump(layered(phase_path, args.gains)),
                         pathlib.Path(args.timing).read_text() if args.timing else "", fixed)
    base = phase.controller.core
    start = {k: min(hi, max(lo, getattr(base, k)))
             for k, (lo, hi, _log) in _space(phase, args.controller, fixed).items()}
    study = _open_study(url, name, settings, args.population, args.seed, start)  # fails early
    kw = dict(url=url, name=name, settings=settings, phase_file=str(phase_path),
              controller=args.controller, target=args.trials, population=args.population,
              seed=args.seed, nominal=args.nominal, mild=args.mild, timing=args.timing,
              actuator=args.actuator, wide=args.wide, max_switching=args.max_switching,
              min_wide=args.min_wide, fixed=fixed, gains=args.gains, max_ss=args.max_ss,
              threads=max(1, (os.cpu_count() or 1) // args.workers))   # the cores, shared
    t0 = time.monotonic()
    _run_workers(kw, args.workers, args.quiet)
    if _STOP:
        print(f"tune: stopped; the study is kept in {url}: run the same command to resume",
              file=sys.stderr)
        return 130
    _settle(study)              # other machines' trials in flight: chosen from all of them
    wall = time.monotonic() - t0
    ev = evaluated(study)
    if not ev:
        raise TuneError(f"study {name!r}: no candidate passed the parameter rules")
    best, e = tuning.choose(ev, args.max_switching, args.min_wide)
    # as written to the file (6 significant digits), so the held-out figures are its own
    values = {k: float(tuning.yaml_number(best.params[k]))
              for k in _space(phase, args.controller, fixed)}
    held = tuning.evaluate(phase, [tuning.candidate(phase, values)],
                           tuning.design(args.held_out // 2, args.held_out - args.held_out // 2,
                                         args.seed + tuning.HELD_OUT_OFFSET, args.wide),
                           timing=model, max_ss=args.max_ss)[0]
    header = _header(args, phase_path, name, best, e, held)
    tuning.write_tuned(phase_path, out, args.controller, values, header,
                       f"tuned ({name} #{best.number})", actuator=args.actuator, fixed=fixed,
                       gains=args.gains)
    summary = {"study": name, "storage": url, "out": str(out), "trial": best.number,
               "params": values, "design": e.__dict__, "held_out": held.__dict__,
               "wall_s": round(wall, 1), "workers": args.workers,
               "trials_by_worker": _by_worker(study)}
    print(json.dumps(json_safe(summary), indent=1))
    return 0


def entry():
    from adrc_attitude.cli import run_main

    def guarded(argv):
        try:
            return main(argv)
        except TuneError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
    sys.exit(run_main(guarded))


if __name__ == "__main__":
    entry()
