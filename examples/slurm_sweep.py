"""Run a turnover study on a Slurm cluster, with dask-jobqueue starting the Dask workers as jobs.

    pip install "turnover[slurm]"     # turnover with dask-jobqueue (or: pip install dask-jobqueue)
    python examples/slurm_sweep.py python/turnover/data/studies/periodic-2d.toml --out /scratch/$USER/studies/2d \\
        --partition compute --account myproject --jobs 10 --cores 32 --walltime 24:00:00

Run it on the login node (or in a small, long job of its own): this process is the Dask
scheduler and the sweep's driver. It asks Slurm for --jobs jobs, each a node slice with --cores
single-threaded Dask workers (one realisation each at a time), and submits every realisation
of the study as a task (turnover.sweep.sweep, docs/sweeps.md). Each worker writes its run
directories straight into --out, so --out must be on a file system that the compute nodes
share with this node (not a node-local /tmp).

When the driver is stopped (Ctrl-C, the login session ends, the walltime of the driver's own
job), its worker jobs end too; run the same command with --resume to continue: finished runs are
skipped, interrupted ones continue from their last checkpoint. A worker job that reaches its
walltime or is preempted kills the runs on it; their tasks are rescheduled on other workers
and continue from the runs' checkpoints (at most observe.checkpoint_every time units are
computed again). Pick --walltime well above one realisation's wall time (about 1 hour for a
paper-size 2D run on one core, docs/sweeps.md) so that this stays rare.

Memory: a worker needs about 0.2 GB for a paper-size run (docs/sweeps.md); --memory-per-core
sets what Slurm reserves and where Dask pauses and restarts a worker.

Not run by the tests; check the job script it would submit with --dry-run.
"""

from __future__ import annotations

import argparse
import sys

import dask


def main() -> int:
    parser = argparse.ArgumentParser(description="Run a turnover study on Slurm.")
    parser.add_argument("study", help="the study file (TOML), e.g. python/turnover/data/studies/periodic-2d.toml")
    parser.add_argument("--out", required=True, help="study directory on a shared file system")
    parser.add_argument("--scale", choices=["quick", "paper"], default=None)
    parser.add_argument("--resume", action="store_true", help="continue the study in --out")
    parser.add_argument("--partition", default=None, help="Slurm partition (sbatch -p)")
    parser.add_argument("--account", default=None, help="Slurm account (sbatch -A)")
    parser.add_argument("--jobs", type=int, default=4, help="worker jobs to keep running")
    parser.add_argument("--cores", type=int, default=16, help="cores (= workers) per job")
    parser.add_argument("--memory-per-core", type=float, default=1.0, help="GB per worker")
    parser.add_argument("--walltime", default="24:00:00", help="walltime of each worker job")
    parser.add_argument(
        "--local-directory",
        default="$TMPDIR",
        help="node-local scratch for Dask's own files (spilling, logs), not the results",
    )
    parser.add_argument("--dry-run", action="store_true", help="print the job script and stop")
    args = parser.parse_args()

    from dask_jobqueue import SLURMCluster

    from turnover.study import Study, StudyError
    from turnover.sweep import sweep

    try:
        study = Study.from_toml(args.study, scale=args.scale)  # fails here, before any job
    except StudyError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1

    # A realisation whose worker dies (preemption, node failure, walltime) is rescheduled;
    # allow a few such deaths per task before the sweep gives it up (the scheduler runs here).
    dask.config.set({"distributed.scheduler.allowed-failures": 10})
    cluster = SLURMCluster(
        queue=args.partition,
        account=args.account,
        cores=args.cores,
        processes=args.cores,  # one single-threaded worker process per core
        memory=f"{args.memory_per_core * args.cores:g}GB",
        walltime=args.walltime,
        local_directory=args.local_directory,
        python=sys.executable,  # the workers run the same environment as this process
        job_name="turnover-sweep",
        job_script_prologue=["export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1"],
    )
    if args.dry_run:
        print(cluster.job_script())
        cluster.close()
        return 0
    print(f"{study!r}; Dask dashboard (if bokeh is installed): {cluster.dashboard_link}")
    cluster.scale(jobs=args.jobs)  # or cluster.adapt(minimum_jobs=1, maximum_jobs=args.jobs)
    try:
        result = sweep(study, args.out, scheduler=cluster, resume=args.resume)
    except StudyError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("interrupted; continue with the same command and --resume", file=sys.stderr)
        return 130
    finally:
        cluster.close()
    print(
        f"{result.out}: {result.finished} of {result.total} runs finished "
        f"({result.computed} computed now), {len(result.failed)} failed, {result.wall_s:.0f} s"
    )
    return 1 if result.failed else 0


if __name__ == "__main__":
    sys.exit(main())
