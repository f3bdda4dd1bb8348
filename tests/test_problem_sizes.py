"""The sizes of the two MPC problems, against the counts of their formulations.

Independent source: the closed-form counts written out here from the formulations. The
NMPC's multiple-shooting NLP has a state of 5 at every stage ``0..N`` and an input of 2
at every stage ``0..N-1``: ``5 (N + 1) + 2 N`` variables (145 at the paper's N = 20).
The LTV MPC's QP has the same states and inputs and four contact forces at every stage
``1..N``: ``5 (N + 1) + 2 N + 4 N`` variables (225); its constraints are the measured
initial state (5 rows) and, per stage, the linearised dynamics (5), the box's twist
equal to the limit surface's twist of the forces (3) and the two friction cones
``|f_t| <= mu f_n`` (2 rows each): ``5 + 12 N`` (245). The variable bounds (speeds,
accelerations, ``f_n >= 0``) are bounds, not constraint rows.

The sizes are read from what each solver was built with (the CasADi function's inputs)
and from the public plan and problem views.
"""

import pytest

from motioncone.cases import PAPER_PUSH

pytest.importorskip("casadi")

from motioncone.planning import StablePushingMPC  # noqa: E402
from motioncone.planning.ltv_mpc import LTVPushingMPC  # noqa: E402

#: The paper's horizon.
PAPER_HORIZON = 20
#: Per stage: the state (x, y, theta, v, omega), the input (a, alpha), the forces
#: (f_n1, f_t1, f_n2, f_t2).
STATE, INPUT, FORCES = 5, 2, 4


def nmpc_variables(n):
    return STATE * (n + 1) + INPUT * n


def ltv_variables(n):
    return STATE * (n + 1) + INPUT * n + FORCES * n


def ltv_constraints(n):
    dynamics, twist, cones = STATE, 3, 2 * 2
    return STATE + n * (dynamics + twist + cones)


def test_the_closed_forms_give_the_documented_sizes():
    assert nmpc_variables(PAPER_HORIZON) == 145
    assert (ltv_variables(PAPER_HORIZON), ltv_constraints(PAPER_HORIZON)) == (225, 245)


@pytest.mark.parametrize("n", [PAPER_HORIZON, 7])
def test_the_nmpc_has_five_per_state_and_two_per_input(n):
    mpc = StablePushingMPC(PAPER_PUSH, horizon=n)
    # what the NLP solver was built with
    assert mpc._solver.size1_in("x0") == nmpc_variables(n)
    # what a solve returns: the decision vector and the plan it unpacks into
    sol = mpc.solve([0.0, 0.0, 0.0, 0.0, 0.0], [2.0, 0.0])
    assert sol.warm["x"].shape == (nmpc_variables(n),)
    assert sol.states.size + sol.inputs.size == nmpc_variables(n)


@pytest.mark.parametrize("n", [PAPER_HORIZON, 7])
def test_the_ltv_qp_has_the_forces_and_their_rows(n):
    mpc = LTVPushingMPC(PAPER_PUSH, horizon=n)
    # the QP handed to the solver: its constraint matrix is (rows, variables)
    assert mpc._qp.sparsity_in("a").shape == (ltv_constraints(n), ltv_variables(n))
    assert mpc._qp.sparsity_in("h").shape == (ltv_variables(n), ltv_variables(n))
    assert mpc.decision_variables == ltv_variables(n)
    assert mpc.decision_variables_per_stage == STATE + INPUT + FORCES
    # the same problem before linearisation has the same variables and rows
    prob = mpc.nonlinear_problem([0.0, 0.0, 0.0, 0.0, 0.0], [2.0, 0.0])
    assert prob["nlp"]["x"].shape == (ltv_variables(n), 1)
    assert len(prob["lbg"]) == ltv_constraints(n)
