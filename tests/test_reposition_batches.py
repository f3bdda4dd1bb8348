"""The repositioning planner's search prepares children in batches: the same plans.

A node's children (their collision tests and shot tables) are made together with those
of the next nodes of the open list. One node a batch is the plain search (each node's
children made when it is expanded): both must return the same plan, step for step, and
expand as many nodes, on a scene that needs a repositioning among ellipses and on one
where the search proves that no plan exists.
"""

import numpy as np
import pytest

from motioncone.cases import PAPER_PUSH
from motioncone.planning import EllipticalObstacle, reposition
from motioncone.planning.reposition import PushPhase, plan_repositioning_push

WORKSPACE = (-3.0, 3.0, -3.0, 3.0)
AMONG_ELLIPSES = dict(
    start=(2.268078127552659, -1.0695194274412105, 2.870714882704916),
    goal=(1.040726733324834, -0.36697003941213246),
    obstacles=[EllipticalObstacle(0.24536486070369623, -1.8257983032855707,
                                  0.336445502879963, 0.15318066108148268, 2.4543485381423147),
               EllipticalObstacle(-0.653190041894085, -1.5158018028862212,
                                  0.24625472023992492, 0.16301629380913174,
                                  0.9265294756305107)])
NO_PLAN = dict(start=(1.9178482851361904, 0.892791377460358, 0.8372419402287132),
               goal=(-0.0551965764003568, 1.7409923611428502), obstacles=[])


def _plan(case):
    return plan_repositioning_push(PAPER_PUSH, case["start"], case["goal"],
                                   workspace=WORKSPACE, obstacles=case["obstacles"])


@pytest.mark.parametrize("case", [AMONG_ELLIPSES, NO_PLAN], ids=["ellipses", "no_plan"])
def test_batched_children_give_the_plan_of_one_node_a_batch(case, monkeypatch):
    batched = _plan(case)
    monkeypatch.setattr(reposition, "PREPARE_BATCH", 1)
    plain = _plan(case)
    assert (batched.status, batched.expansions) == (plain.status, plain.expansions)
    assert batched.expansions > 20  # a real search, with batches of several nodes
    assert batched.cost == plain.cost or abs(batched.cost - plain.cost) < 1e-12
    assert len(batched.steps) == len(plain.steps)
    for a, b in zip(batched.steps, plain.steps, strict=True):
        assert type(a) is type(b)
        if isinstance(a, PushPhase):
            assert (a.face, a.path.word) == (b.face, b.path.word)
            np.testing.assert_allclose([g.length for g in a.path.segments],
                                       [g.length for g in b.path.segments], atol=1e-12)
        else:
            assert (a.from_face, a.to_face) == (b.from_face, b.to_face)
            np.testing.assert_allclose(a.poses, b.poses, atol=1e-12)


def test_the_scene_among_ellipses_needs_a_repositioning():
    plan = _plan(AMONG_ELLIPSES)
    assert str(plan.status) == "found" and len(plan.repositionings) >= 1
    assert str(_plan(NO_PLAN).status) == "no_plan_at_resolution"
