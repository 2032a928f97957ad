# SPDX-License-Identifier: GPL-3.0-or-later
"""hevctl: robust and adaptive speed control of a hybrid electric vehicle (Yadav & Gaur).

The C++ core of hevctl with numpy arrays in and out and python-control's names where the two
overlap (docs/python.md):

- ``hevctl.lti``: TransferFunction, StateSpace, step/impulse/forced responses, bode,
  stability_margins, disk_margin, step_info, hinf_norm, c2d, reductions;
- ``hevctl.robust``: mixsyn (with hinfopt's trace), hinfsyn, augw, kharitonov, IntervalPlant,
  montecarlo (LTI and nonlinear);
- ``hevctl.plant``: Table 1's parameter sets, linearize, trim;
- ``hevctl.simulate``, ``hevctl.analyze``, ``hevctl.reduce``, ``hevctl.reproduce``: the CLI's
  commands, with the same option names.

The commands return typed, read-only objects (Simulation, LoopAnalysis, Reduction,
robust.MixsynResult, robust.KharitonovResult, robust.LtiMonteCarloResult,
robust.NonlinearMonteCarloResult) built from the structs the CLI prints from, each with the
CLI's --json document as ``.json``; all but Simulation also read as that document (a
collections.abc.Mapping: ``obj["key"]``, ``in``, ``keys()``, ``==``). reproduce returns
results.json as a dict.

Bad input raises ValueError with the CLI's message; numerical failures raise
``hevctl.NumericalError`` (``.status``, ``.result``).
"""

import collections.abc as _abc
import sys as _sys

from . import _core
from ._core import (LoopAnalysis, NumericalError, Reduction, Simulation, analyze, lti, plant,
                    reduce, reproduce, robust, simulate)

__version__ = _core.__version__
__all__ = ["LoopAnalysis", "NumericalError", "Reduction", "Simulation", "analyze", "lti",
           "plant", "reduce", "reproduce", "robust", "simulate"]

# `import hevctl.lti` and `from hevctl.lti import TransferFunction` as for a package.
for _name in ("lti", "robust", "plant"):
    _sys.modules[__name__ + "." + _name] = getattr(_core, _name)
del _name

# The results that read as their --json document (their __getitem__, keys, items, ... delegate
# to it): Mappings for isinstance and the code that asks.
for _cls in (LoopAnalysis, Reduction, robust.MixsynResult, robust.KharitonovResult,
             robust.LtiMonteCarloResult, robust.NonlinearMonteCarloResult):
    _abc.Mapping.register(_cls)
del _cls
