"""``motioncone.planning`` imports without CasADi; building an MPC without it names the extra.

CasADi is the ``plan`` extra: importing the package and its planning subpackage must not
load it (checked in a fresh interpreter, where nothing else has imported it), and
building an MPC where it cannot be imported raises one ImportError that tells the user
what to install.
"""

import sys

import pytest

from motioncone.cases import PAPER_PUSH
from motioncone.planning import LTVPushingMPC, StablePushingMPC

from .helpers import modules_after


def test_import_motioncone_planning_does_not_import_casadi():
    loaded = modules_after("import motioncone\nimport motioncone.planning\n"
                            "from motioncone.planning import StablePushingMPC, LTVPushingMPC")
    assert "motioncone.planning.mpc" in loaded  # the MPC's module itself was imported
    assert not {m for m in loaded if m.split(".")[0] == "casadi"}


@pytest.mark.parametrize("mpc_class", [StablePushingMPC, LTVPushingMPC])
def test_building_an_mpc_without_casadi_names_the_plan_extra(mpc_class, monkeypatch):
    monkeypatch.setitem(sys.modules, "casadi", None)  # `import casadi` now fails
    with pytest.raises(ImportError, match=r'pip install "motioncone\[plan\]"'):
        mpc_class(PAPER_PUSH)
