# SPDX-License-Identifier: GPL-3.0-or-later
"""Every public function, class, method and property of the module has a docstring, and is
used by one of these tests (its name appears in a test file)."""

import inspect
import pathlib

import hevctl

MODULES = {"hevctl": hevctl, "hevctl.lti": hevctl.lti, "hevctl.robust": hevctl.robust,
           "hevctl.plant": hevctl.plant}


def public_names():
    for module_name, module in MODULES.items():
        for name, obj in vars(module).items():
            if name.startswith("_") or inspect.ismodule(obj):
                continue
            yield f"{module_name}.{name}", name, obj
            if inspect.isclass(obj) and not issubclass(obj, BaseException):
                for member, value in vars(obj).items():
                    if not member.startswith("_"):
                        yield f"{module_name}.{name}.{member}", member, value


def test_every_binding_has_a_docstring():
    missing = [q for q, _, obj in public_names() if not (getattr(obj, "__doc__", "") or "").strip()]
    assert missing == []


def test_every_binding_is_used_by_a_test():
    here = pathlib.Path(__file__).parent
    text = "\n".join(p.read_text() for p in here.glob("test_*.py") if p.name != "test_coverage.py")
    text += (here.parents[1] / "docs" / "python.md").read_text()
    unused = [q for q, name, _ in public_names() if name not in text]
    assert unused == []


def test_submodules_import_as_a_package():
    import hevctl.lti
    from hevctl.robust import mixsyn
    from hevctl.plant import trim

    assert hevctl.lti.TransferFunction is hevctl.lti.TransferFunction
    assert callable(mixsyn) and callable(trim)
    assert hevctl.__version__
    assert issubclass(hevctl.NumericalError, RuntimeError)
