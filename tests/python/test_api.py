# SPDX-License-Identifier: BSD-3-Clause
"""The module's surface: every public name has a type stub and a docstring."""
import ast
import inspect
import os

import pytest

import omniprof

STUB = os.path.join(os.path.dirname(__file__), "..", "..", "python_bindings", "omniprof", "__init__.pyi")


def stub_names():
    tree = ast.parse(open(STUB).read())
    names = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            names[node.name] = {n.name if isinstance(n, ast.FunctionDef) else n.target.id
                                for n in node.body if isinstance(n, (ast.FunctionDef, ast.AnnAssign))}
        elif isinstance(node, ast.FunctionDef):
            names[node.name] = set()
        elif isinstance(node, ast.AnnAssign):
            names[node.target.id] = set()
        elif isinstance(node, ast.Assign):
            names.update({t.id: set() for t in node.targets})
    return names


def public(obj):
    return sorted(n for n in vars(obj) if not n.startswith("_"))


def test_every_public_name_has_a_stub():
    stubs = stub_names()
    missing = []
    for name in (n for n in dir(omniprof) if not n.startswith("_")):
        if inspect.ismodule(getattr(omniprof, name)):
            continue  # pure-Python submodules (omniprof.distributed) document themselves
        if name not in stubs:
            missing.append(name)
            continue
        obj = getattr(omniprof, name)
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            missing += [f"{name}.{m}" for m in public(obj) if m not in stubs[name]]
    assert missing == []
    assert not set(stubs) - set(dir(omniprof)), "stubs for names the module does not have"


def described(doc):
    """A pybind11 docstring says more than the signature line(s)."""
    lines = [l for l in (doc or "").splitlines() if l.strip()]
    return any("(" not in l or not l.split("(")[0].isidentifier() for l in lines)


def test_every_class_and_function_is_documented():
    undocumented = []
    for name in (n for n in dir(omniprof) if not n.startswith("_")):
        obj = getattr(omniprof, name)
        if inspect.isclass(obj):
            if not (obj.__doc__ or "").strip():
                undocumented.append(name)
            if issubclass(obj, BaseException):
                continue
            for m in public(obj):
                member = vars(obj)[m]
                if not isinstance(member, property) and callable(member) and not described(member.__doc__):
                    undocumented.append(f"{name}.{m}")
        elif callable(obj) and not described(obj.__doc__):
            undocumented.append(name)
    assert undocumented == []


@pytest.mark.parametrize("name, words", [("Extractor", ["pixels", "uint16", "GIL"]),
                                         ("SensorModel", ["metres", "pixels"]),
                                         ("ParamEstimate", ["focal_length", "residual", "frames_used"]),
                                         ("Source", ["aravis:", "GIL"])])
def test_help_explains_arguments_and_units(name, words):
    text = omniprof.__dict__[name].__doc__
    assert all(w in text for w in words)
