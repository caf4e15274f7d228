"""Campaign throughput on Dask against single flights: ``python benchmarks/bench_campaign.py``.

Three rates of the same short flights (the ``nominal`` scenario, ``--stop-time`` s, the
aerodynamic-uncertainty dispersions):

- single, warm: flights one after the other in this process through the campaign's own
  :func:`~orchestration.campaigns.worker.fly` (the scenario bound once; the first flight, which
  pays the FMUs' start-up, is not timed);
- single, cold: one ``run.py`` process per flight (what flying them without a campaign costs:
  start-up and plots every time);
- independent: K processes (no Dask) each flying warm flights at the same time, in the manner
  of the single warm ones: what the machine itself gives K concurrent flights (shared caches,
  memory bandwidth, the clock under load, vCPUs that share a host core);
- campaign: a LocalCluster of K single-thread workers, every worker warmed by one flight, then
  ``--flights`` flights through :func:`~orchestration.campaigns.runner.fly_all` (journal
  included).

It prints the rates, the ratio campaign / (K x single warm) (the goal: >= 0.8 on K free cores),
its two factors, the machine's (independent / (K x single warm)) and Dask's (campaign /
independent), and the load average before and after: on a shared machine the ratios say as
much about the other processes as about the campaign.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from orchestration.campaigns.application import installed_application
from orchestration.campaigns.cluster import campaign_client, default_workers
from orchestration.campaigns.dispersions import load_dispersions
from orchestration.campaigns.plan import check_against, draw
from orchestration.campaigns.results import Journal
from orchestration.campaigns.runner import FlightSettings, fly_all
from orchestration.campaigns.worker import FlightTask, Scenario, bound_system, digest_of, fly
from orchestration.hooks import prepare

REPO = Path(__file__).resolve().parent.parent


def _load() -> str:
    return "load average " + ", ".join(f"{v:.2f}" for v in os.getloadavg()) + \
        f" on {os.cpu_count()} cores"


def _independent(scenario: Scenario, tasks: list[FlightTask]) -> float:
    """One of the K independent processes: a warm-up flight, then ``tasks[1:]`` timed [s]."""
    fly(scenario, tasks[0])
    started = time.perf_counter()
    for task in tasks[1:]:
        fly(scenario, task)
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=default_workers())
    parser.add_argument("--flights", type=int, default=None, help="timed campaign flights "
                        "(default 4 per worker)")
    parser.add_argument("--stop-time", type=float, default=10.0)
    parser.add_argument("--singles", type=int, default=2, help="timed single flights of each kind")
    args = parser.parse_args()
    flights = args.flights or 4 * args.workers
    per_process = max(1, flights // args.workers)  # the independent processes' timed flights
    print(_load(), flush=True)
    archive = prepare(REPO / "ssp" / "nominal.ssp")
    data = archive.read_bytes()
    scenario = Scenario(str(archive), data, None, digest_of(data), args.stop_time)
    application = installed_application()
    dispersions = load_dispersions(REPO / "ssp" / "dispersions" / "aero-inertia.toml")
    types = check_against(dispersions, application.noise_seeds, bound_system(scenario))
    plan = draw(dispersions, application.noise_seeds, types,
                # the start-up, the singles, each independent process's warm-up and flights,
                # each worker's warm-up, the campaign's flights
                1 + args.singles + args.workers * (1 + per_process) + args.workers + flights,
                seed=1)
    variants = application.variants(["INDI-TW"])  # the application's own --set for the law
    sets = [(*variants["INDI-TW"], *texts) for texts in plan.texts]
    settings = FlightSettings(application.history, 0.5, 3600.0)

    def task(i: int) -> FlightTask:
        return FlightTask(i, "INDI-TW", sets[i], settings.history, settings.history_step,
                          settings.timeout)

    fly(scenario, task(0))  # the start-up
    started = time.perf_counter()
    for i in range(1, 1 + args.singles):
        fly(scenario, task(i))
    warm = (time.perf_counter() - started) / args.singles
    started = time.perf_counter()
    for i in range(1, 1 + args.singles):
        command = [sys.executable, "-m", "orchestration.run", str(archive), "--no-build",
                   "--quiet", "--stop-time", repr(args.stop_time),
                   "--out", tempfile.mkdtemp(prefix="bench-campaign-")]
        subprocess.run([*command, *[w for s in sets[i] for w in ("--set", s)]], check=True)
    cold = (time.perf_counter() - started) / args.singles
    print(f"single flight of {args.stop_time:g} s: {warm:.2f} s warm (in-process), {cold:.2f} s "
          f"cold (run.py per flight)", flush=True)

    first = 1 + args.singles
    batches = [[task(first + k * (1 + per_process) + j) for j in range(1 + per_process)]
               for k in range(args.workers)]
    with multiprocessing.get_context("spawn").Pool(args.workers) as pool:
        times = pool.starmap(_independent, [(scenario, batch) for batch in batches])
    independent = sum(per_process / t for t in times)
    print(f"independent: {args.workers} processes x {per_process} flights at once: "
          f"{independent:.3f} flights/s", flush=True)

    first += args.workers * (1 + per_process)
    with tempfile.TemporaryDirectory() as folder, \
            campaign_client(args.workers, None) as client:
        journal = Journal(Path(folder))
        warmup = plan.flights(variants)[first:first + args.workers]
        fly_all(client, scenario, warmup, settings, journal, None, 0, 0)
        timed = plan.flights(variants)[first + args.workers:first + args.workers + flights]
        started, cpu = time.perf_counter(), time.process_time()
        done, failed = fly_all(client, scenario, timed, settings, journal, None, 0, 0)
        elapsed, cpu = time.perf_counter() - started, time.process_time() - cpu
        journal.close()
    rate, single = done / elapsed, 1.0 / warm
    print(f"campaign: {done} flights ({failed} not completed) in {elapsed:.2f} s on "
          f"{args.workers} workers: {rate:.3f} flights/s; this process (scheduler, client, "
          f"journal) used {cpu:.2f} s of CPU meanwhile ({100 * cpu / elapsed:.0f} % of a core)")
    print(f"ratio campaign / (K x single warm) = {rate / (args.workers * single):.2f} "
          f"(goal >= 0.8) = machine {independent / (args.workers * single):.2f} (independent / "
          f"(K x single warm)) x Dask {rate / independent:.2f} (campaign / independent); "
          f"campaign / (K x single cold) = {rate * cold / args.workers:.2f}")
    print(_load())


if __name__ == "__main__":
    main()
    sys.stdout.flush()
    os._exit(0)
