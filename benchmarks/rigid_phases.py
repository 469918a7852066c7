"""Where the 6-DOF loop's time goes on the default case: each phase of a step timed on its own.

numba has no profiler, so the loop of `floeflow.dem.kernels.rigid_threads` is replayed on one
thread with the process CPU clock (libc ``clock()``, 1 us resolution, summed over the steps) read
between its phases: kicks, drift, list rebuild, the pair phase, the hull phase, tally and gather,
the velocity-dependent fluid load, the second kick, the static fluid load (with its r-RESPA
kick). The state is the default case's (`floeflow run`, 6-DOF) captured at the first DEM call
from ``--at`` seconds on (the run is stopped there), stored in ``--state`` and reused. Prints the
CPU ns per floe-step of each phase and its share, and the classes of floes and pairs: floes the
hull test skipped by their cached clearance, floes tested, floes near the hull (the full test),
listed pairs per floe, pairs past the bounding-box test and touching pairs per step. CPU time,
one thread: a share of a loaded machine distorts it less than wall time.

Usage: ``PYTHONPATH=src python benchmarks/rigid_phases.py [--steps 1500] [--at 6]``
"""

from __future__ import annotations

import argparse
import ctypes
import pickle
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
from numba import njit

import floeflow.dem.rigid_simulation as rigid_simulation
from floeflow.case import load_case
from floeflow.dem import rigid_stepping as rsg
from floeflow.dem.kernels import rigid_step as rst
from floeflow.dem.kernels import rigid_threads as rt
from floeflow.dem.kernels.rigid_contact import HULL_LIPSCHITZ
from floeflow.dem.kernels.rigid_types import AdvanceInputs, RigidArrays, RigidTally
from floeflow.run.driver import run_case

_libc = ctypes.CDLL(None)
_clock = _libc.clock
_clock.restype = ctypes.c_long
_clock.argtypes = []

PHASES = ("kick 1", "drift", "list rebuild", "pairs", "hull", "tally + gather", "fast load",
          "kick 2", "static load + kick")  # fmt: skip


class _Captured(Exception):
    """Stops the run once the state is stored."""


def capture(at_s: float, path: Path) -> None:
    """Run the default case in 6-DOF and store (model, state, dt [s], keywords) of the first
    `advance_rigid` call at or after ``at_s`` [s] in ``path``."""
    original = rigid_simulation.advance_rigid

    def hook(model: Any, state: Any, n_steps: int, dt: float, **kw: Any) -> Any:
        if state.time_s >= at_s:
            path.write_bytes(pickle.dumps((model, state, dt, kw)))
            raise _Captured
        return original(model, state, n_steps, dt, **kw)

    rigid_simulation.advance_rigid = hook  # type: ignore[assignment]
    try:
        case = load_case(None, [f"run.duration={max(12.0, 2 * at_s)}", "dem.model=6dof"])
        run_case(case, Path(tempfile.mkdtemp(prefix="floeflow-phases-")))
    except _Captured:
        pass
    finally:
        rigid_simulation.advance_rigid = original  # type: ignore[assignment]


@njit
def replay(inp, st, pairs, dt, fe, n_steps, tally, acc, cnt):  # type: ignore[no-untyped-def]
    """``n_steps`` steps of `rigid_threads._thread_steps` on one thread; CPU us per phase
    (`PHASES`) added into ``acc``, the class counts into ``cnt``."""
    b = inp.bodies
    hp = inp.hydro
    flow = inp.flow
    n = b.radius.shape[0]
    w = rt.new_work(pairs, n, 1)
    rst.static_range(b, hp, flow, st, w.slow, w.vol, 0, n)
    rst.fast_range(b, hp, flow, st, inp.external_force, inp.external_torque, w.vol, w.fast, 0, n)
    half = 0.5 * dt
    limit = 0.25 * pairs.skin * pairs.skin
    for step in range(n_steps):
        par = step & 1
        t0 = _clock()
        if step % fe == 0:
            rst._kick_range(b, st, w.slow, 0.5 * min(fe, n_steps - step) * dt, 0, n)
        rst._kick_range(b, st, w.fast, half, 0, n)
        t1 = _clock()
        rst._drift_range(b, st, pairs.reference, dt, 0, n, w.moved, w.nan_at, 0)
        t2 = _clock()
        if w.moved[0] > limit:
            pairs = rst.build_list(st.position, b.bound_radius, pairs.skin, pairs)
            w = rt._relisted(w, pairs, n)
            cnt[5] += 1
        t3 = _clock()
        for i in range(n):  # the hull phase's skip test, counted (outside the timings)
            if w.hull_clear[i] > 0.0:
                ref = w.hull_ref[i]
                q = rst._q(st, i)
                dx = st.position[i, 0] - ref[0]
                dy = st.position[i, 1] - ref[1]
                dz = st.position[i, 2] - ref[2]
                dot = q[0] * ref[3] + q[1] * ref[4] + q[2] * ref[5] + q[3] * ref[6]
                moved = np.sqrt(dx * dx + dy * dy + dz * dz) + 2.0 * b.bound_radius[i] * np.sqrt(
                    max(0.0, 1.0 - dot * dot)
                )
                if HULL_LIPSCHITZ * moved < w.hull_clear[i]:
                    cnt[0] += 1
                    continue
            cnt[1] += 1
        cnt[2] += w.hull_hot[par ^ 1].sum()
        cnt[3] += pairs.pair_i.shape[0]
        cnt[4] += w.pair_hot[par ^ 1].sum()
        t4 = _clock()
        rt._pair_phase(0, 1, b, inp.law, st, pairs, w, par, dt, True)
        t5 = _clock()
        rt._hull_phase(0, 1, b, inp.law, inp.hull, inp.regions, st, w, par, dt, True)
        t6 = _clock()
        rt.tally_step(st, w, tally, par, 1, dt)
        rt._gather(st, pairs, w, True, 0, n)
        t7 = _clock()
        rst.fast_range(b, hp, flow, st, inp.external_force, inp.external_torque, w.vol, w.fast,
                       0, n)  # fmt: skip
        t8 = _clock()
        rst._kick_range(b, st, w.fast, half, 0, n)
        t9 = _clock()
        if (step + 1) % fe == 0 or step + 1 == n_steps:
            rst.static_range(b, hp, flow, st, w.slow, w.vol, 0, n)
            rst._kick_range(b, st, w.slow, 0.5 * min(fe, n_steps - (step // fe) * fe) * dt, 0, n)
        t10 = _clock()
        for k, dtk in enumerate((t1 - t0, t2 - t1, t3 - t2, t5 - t4, t6 - t5, t7 - t6, t8 - t7,
                                 t9 - t8, t10 - t9)):  # fmt: skip
            acc[k] += dtk
        cnt[6] += w.pair_res[par, 0, 2]
        cnt[7] += w.hull_res[par, 0, 2]


def _arrays(model: Any, state: Any) -> RigidArrays:
    return RigidArrays(
        state.position_m.copy(),
        state.orientation.copy(),
        state.velocity_m_s.copy(),
        rsg.body_momentum(model, state),
        state.contact_force_n.copy(),
        state.contact_torque_n_m.copy(),
        state.hull_spring_m.copy(),
        (np.linalg.norm(state.hull_spring_m, axis=1) > 0).astype(np.int8),
    )


def profile(path: Path, n_steps: int) -> None:
    """Print the phase times and class counts of ``n_steps`` steps from the stored state."""
    model, state, dt, kw = pickle.loads(path.read_bytes())
    n = state.n_floes
    fe = kw["fluid_every"]
    cp, hp = rsg._params(model)
    inp = AdvanceInputs(rsg._bodies(model), cp, hp, kw["flow"], model.hull, True,
                        model.hull_regions, np.zeros((n, 3)), np.zeros((n, 3)))  # fmt: skip
    tally = RigidTally(np.zeros(3), np.zeros((n, 3)), np.zeros(n, dtype=np.int64),
                       np.zeros(2, dtype=np.int64),
                       np.zeros((len(model.hull_region_names), 3)))  # fmt: skip
    acc = np.zeros(len(PHASES), dtype=np.int64)
    cnt = np.zeros(8, dtype=np.int64)
    replay(inp, _arrays(model, state), rsg._pairs_of(model, state, kw["skin_m"]), dt, fe, 2,
           tally, acc, cnt)  # compile  # fmt: skip
    acc[:] = 0
    cnt[:] = 0
    replay(inp, _arrays(model, state), rsg._pairs_of(model, state, kw["skin_m"]), dt, fe,
           n_steps, tally, acc, cnt)  # fmt: skip
    fs = n * n_steps
    total = acc.sum()
    print(f"t = {state.time_s:.2f} s: {n} floes, {n_steps} steps of {dt:.3g} s, static load "
          f"every {fe} steps; CPU ns per floe-step, one thread")  # fmt: skip
    for name, us in zip(PHASES, acc, strict=True):
        print(f"  {name:20s} {1e3 * us / fs:7.1f}  {100 * us / total:5.1f} %")
    print(f"  {'total':20s} {1e3 * total / fs:7.1f}")
    print(f"hull: per floe-step {cnt[0] / fs:.3f} skipped by the clearance, {cnt[1] / fs:.3f} "
          f"tested, {cnt[2] / fs:.4f} near (full test); "
          f"{cnt[7] / n_steps:.2f} contacts per step")  # fmt: skip
    print(f"pairs: {cnt[3] / fs:.3f} listed per floe, {cnt[4] / n_steps:.1f} past the box test "
          f"and {cnt[6] / n_steps:.1f} touching per step; {cnt[5]} list rebuilds")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=1500)
    parser.add_argument("--at", type=float, default=6.0, help="capture time [s]")
    parser.add_argument(
        "--state", type=Path, default=Path(tempfile.gettempdir()) / "floeflow-6dof-state.pkl"
    )
    args = parser.parse_args()
    if not args.state.exists():
        capture(args.at, args.state)
    profile(args.state, args.steps)


if __name__ == "__main__":
    main()
