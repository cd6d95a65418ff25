"""The public API's hygiene: every public class, function, method and
property has a docstring (also the native module's functions, from the Rust
doc comments); reprs are readable and evaluate back to equal objects; the
typing marker ships.

Run: ``pytest tests/python/test_api.py``.
"""

from __future__ import annotations

import inspect
from pathlib import Path

import numpy as np
import pytest

import hyperplate as hp
from hyperplate import (  # noqa: F401
    Disk,
    Goal,
    Limits,
    Model,
    Object,
    Plate,
    Polygon,
    Rectangle,
    SensorModel,
    Sinusoid,
    Tolerance,
    _native,
    plot,
)


def public_objects():
    for mod in (hp, plot):
        for name in mod.__all__:
            obj = getattr(mod, name)
            if inspect.isclass(obj) or inspect.isfunction(obj):
                yield f"{mod.__name__}.{name}", obj
                if inspect.isclass(obj):
                    for m, v in vars(obj).items():
                        if m.startswith("_"):
                            continue
                        f = v.__func__ if isinstance(v, (classmethod, staticmethod)) else v
                        if callable(f) or isinstance(f, property):
                            yield f"{mod.__name__}.{name}.{m}", f


@pytest.mark.parametrize("name, obj", list(public_objects()))
def test_docstring(name, obj) -> None:
    assert (obj.__doc__ or "").strip(), f"{name} has no docstring"


def test_native_docstrings() -> None:
    funcs = [getattr(_native, n) for n in dir(_native) if callable(getattr(_native, n)) and not n.startswith("_")]
    assert len(funcs) > 15
    for f in funcs:
        assert (f.__doc__ or "").strip(), f.__name__


def test_typing_marker_and_stub() -> None:
    pkg = Path(hp.__file__).parent
    assert (pkg / "py.typed").exists()
    stub = (pkg / "_native.pyi").read_text()
    for n in dir(_native):
        if not n.startswith("_") and callable(getattr(_native, n)):
            assert f"def {n}(" in stub or f"class {n}:" in stub, f"_native.{n} missing from the stub"


REPRS = [
    hp.Disk(radius=0.034),
    hp.Rectangle(length=0.08, width=0.02),
    hp.Polygon(vertices=[(0.0, 0.0), (0.04, 0.0), (0.0, 0.03)]),
    hp.Object(shape=hp.Disk(radius=0.034), mass=0.048, mu=0.6),
    hp.Plate(),
    hp.Model.paper_disk(),
    hp.Sinusoid(x_amplitude=0.008, theta_amplitude=-0.2, frequency=5.0),
    hp.Limits(),
    hp.SensorModel(seed=3),
    hp.Tolerance(),
    hp.Goal(0.07, 0.02, 2.0),
]


@pytest.mark.parametrize("obj", REPRS, ids=lambda o: type(o).__name__)
def test_repr_round_trips(obj) -> None:
    text = repr(obj)
    assert text.startswith(type(obj).__name__ + "(")
    assert eval(text) == obj  # noqa: S307 - our own reprs


def test_result_reprs_are_short() -> None:
    r = hp.simulate(hp.Model.paper_disk(), REPRS[6], (0.05, 0.0, 0.0), steps=100)
    assert "Rollout(n=101" in repr(r) and len(repr(r)) < 200
    assert "Events(" in repr(r.events)
    run = hp.run(hp.Model.paper_disk(), hp.Goal(0.06, 0.0), (0.05, 0.0, 0.0), axes="x", duration=0.1)
    assert repr(run).startswith("Run(goal=Goal(") and len(repr(run)) < 300


def test_shape_geometry() -> None:
    d = hp.Disk(radius=0.034)
    assert d.area() == pytest.approx(np.pi * 0.034**2, rel=1e-12)
    assert d.outline().shape == (64, 2)
    assert d.contains([0.0, 0.0]) and not d.contains([0.035, 0.0])
    assert list(d.contains([[0.0, 0.0], [0.0, 0.05]])) == [True, False]
    p = hp.Polygon(vertices=[(1.0, 1.0), (1.3, 1.0), (1.3, 1.1), (1.0, 1.1)])
    # re-centred on the centroid by the core
    assert np.allclose(p.outline().mean(axis=0), 0.0, atol=1e-12)
    inertia = hp.Model.paper_disk().object.inertia(np.array([0.0, 1.0]))
    # Paper Sec. VI-A: I_x = 14e3 kg mm^2 for the disk at any heading (2 %: the paper's rounding).
    assert np.allclose(inertia["i_x"] * 1e9, 14e3, rtol=0.02)
    # A thin stick along x_m has I_x ~ 0 (the paper's footnote: hard to rotate).
    stick = hp.Object(shape=hp.Rectangle(length=0.1, width=0.001), mass=0.05, mu=0.5)
    assert stick.inertia(0.0)["i_x"] < 1e-3 * stick.inertia(np.pi / 2)["i_x"]


def test_mode_enum_is_the_cores_table() -> None:
    # hp.Mode takes its values from plate-core's Mode::code()/name() (the
    # native MODE_NAMES): one member per core mode, in code order.
    assert [m.name.lower() for m in hp.Mode] == list(_native.MODE_NAMES)
    assert [int(m) for m in hp.Mode] == list(range(len(_native.MODE_NAMES)))
    assert hp.FAULT_NAMES[0] == ""
    assert hp.FAULT_NAMES[-1] == "vision_lost"
    assert len(set(hp.FAULT_NAMES)) == len(hp.FAULT_NAMES) == 8


def all_docstrings():
    """Every docstring of the package's modules (the native one included),
    of the classes and functions defined in them, public or not, and of the
    classes' members."""
    import importlib
    import pkgutil

    mods = [hp] + [importlib.import_module(f"hyperplate.{m.name}") for m in pkgutil.iter_modules(hp.__path__)]
    seen: set[int] = set()
    for mod in mods:
        yield mod.__name__, inspect.getdoc(mod) or ""
        for name, obj in vars(mod).items():
            if id(obj) in seen or not (inspect.isclass(obj) or inspect.isroutine(obj)):
                continue
            if getattr(obj, "__module__", mod.__name__) != mod.__name__:
                continue
            seen.add(id(obj))
            yield f"{mod.__name__}.{name}", inspect.getdoc(obj) or ""
            if inspect.isclass(obj):
                for m, v in vars(obj).items():
                    f = v.__func__ if isinstance(v, (classmethod, staticmethod)) else v
                    if inspect.isroutine(f) or isinstance(f, property):
                        yield f"{mod.__name__}.{name}.{m}", inspect.getdoc(f) or ""


def test_every_exception_named_in_a_docstring_exists() -> None:
    # A docstring that promises `FooError` must name a class the caller can
    # catch: one of hyperplate's own exceptions or a builtin one.
    import builtins
    import re

    missing = []
    checked = 0
    for where, doc in all_docstrings():
        for word in set(re.findall(r"\b[A-Z][A-Za-z0-9]*(?:Error|Exception|Warning)\b", doc)):
            checked += 1
            obj = getattr(hp, word, None) or getattr(builtins, word, None)
            if not (inspect.isclass(obj) and issubclass(obj, BaseException)):
                missing.append(f"{where}: {word}")
    assert not missing, "docstrings name exceptions that do not exist:\n" + "\n".join(sorted(missing))
    assert checked >= 10, f"only {checked} exception names found: the scan is not reading the docstrings"
