# The package as a user installs it (issue 19 item 12): the extension's type stub names everything the module
# has (so it cannot drift from the bindings: regenerate it with python/stubgen.py), every bound member has a
# docstring beyond pybind11's signature, pyproject.toml declares numpy, and `pip install --no-build-isolation`
# of python/ gives an importable package that finds its data (built from the test's own build tree, so it
# takes seconds; a fresh tree is the same code path with a CMake configure in front).
import ast
import inspect
import os
import pathlib
import re
import subprocess
import sys

import pytest

from compliant_control import _core

ROOT = pathlib.Path(__file__).resolve().parents[2]
STUB = ROOT / "python" / "compliant_control" / "_core.pyi"
# Documented elsewhere for now: CompliantController.set_gains's binding is being reworked with its validation
# (issue 19 items 1-2); its docstring comes with that change.
UNDOCUMENTED_FOR_NOW = set()


def public_members(cls, enum_values=True):
    """The class's own public attributes; an enum's values only with enum_values (they are documented in the
    enum's docstring, not one by one)."""
    enum = hasattr(cls, "__members__")
    for name in vars(cls):
        if name.startswith("_"):
            continue
        if enum and name in cls.__members__ and not enum_values:
            continue
        yield name


def module_names():
    top = {n for n in vars(_core) if not n.startswith("__") or n == "__version__"}
    members = {(n, m) for n in top if inspect.isclass(getattr(_core, n))
               and not issubclass(getattr(_core, n), BaseException) for m in public_members(getattr(_core, n))}
    return top, members


def stub_names():
    tree = ast.parse(STUB.read_text(encoding="utf-8"))
    top, members = set(), set()
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            top.add(node.name)
            for item in node.body:
                if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    members.add((node.name, item.name))
                elif isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
                    members.add((node.name, item.target.id))
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            top.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            top.add(node.target.id)
    return top, members


def test_stub_names_every_public_name_of_the_module():
    top, members = module_names()
    stub_top, stub_members = stub_names()
    missing = sorted(top - stub_top) + sorted(f"{c}.{m}" for c, m in members - stub_members)
    assert not missing, f"not in {STUB.name} (regenerate: python/stubgen.py): {missing}"
    stale = sorted(stub_top - top) + sorted(f"{c}.{m}" for c, m in stub_members - members if m != "__init__")
    assert not stale, f"in {STUB.name} but not in the module: {stale}"


def test_the_stub_is_in_the_built_package():
    assert (pathlib.Path(_core.__file__).parent / "_core.pyi").read_text() == STUB.read_text()
    assert (pathlib.Path(_core.__file__).parent / "py.typed").exists()


# pybind11's signature lines: "name(self: T, x: int = 1) -> R", a getter's "(self: T) -> R", "2. name(...)".
SIGNATURE = re.compile(r"^(\d+\. )?[A-Za-z_0-9]*\((self|arg0|\*args).*\)( -> .*)?$")


def doc_beyond_signature(obj):
    doc = inspect.getdoc(obj) or ""
    return "\n".join(ln for ln in doc.splitlines()
                     if not SIGNATURE.match(ln.strip()) and ln.strip() != "Overloaded function.").strip()


def test_every_bound_member_has_a_docstring():
    missing = []
    for name, cls in sorted(vars(_core).items()):
        if name.startswith("__"):
            continue
        if inspect.isclass(cls):
            if not (inspect.getdoc(cls) or "").strip():
                missing.append(name)
            if issubclass(cls, BaseException):
                continue
            for m in public_members(cls, enum_values=False):
                if hasattr(cls, "__members__") and m in ("name", "value"):
                    continue  # pybind11's own enum members
                obj = vars(cls)[m]
                if not doc_beyond_signature(obj.fget if isinstance(obj, property) and not obj.__doc__ else obj):
                    missing.append(f"{name}.{m}")
        elif callable(cls) and not doc_beyond_signature(cls):
            missing.append(name)
    missing = [m for m in missing if m not in UNDOCUMENTED_FOR_NOW]
    assert not missing, f"members without a docstring: {missing}"


def test_pyproject_declares_numpy_and_the_build():
    text = (ROOT / "python" / "pyproject.toml").read_text()
    assert 'dependencies = ["numpy"]' in text and 'build-backend = "setuptools.build_meta"' in text


def test_pip_install_gives_a_working_package(tmp_path):
    build = os.environ.get("COMPLIANT_BUILD_DIR")
    if not build:
        pytest.skip("COMPLIANT_BUILD_DIR is not set (ctest sets it)")
    try:
        import setuptools  # noqa: F401
        import wheel  # noqa: F401
    except ImportError as e:
        pytest.skip(f"pip install --no-build-isolation needs setuptools and wheel ({e})")
    target = tmp_path / "site"
    env = dict(os.environ, COMPLIANT_PIP_BUILD_DIR=os.path.abspath(build))
    env.pop("PYTHONPATH", None)
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-build-isolation", "--no-deps", "--no-index",
                    "--quiet", "--target", str(target), str(ROOT / "python")], check=True, env=env, cwd=tmp_path)
    assert (target / "compliant_control" / "_core.pyi").exists()
    assert (target / "compliant_control" / "data" / "config").is_dir()
    probe = ("import compliant_control as cc, sys; "
             "assert cc.__file__.startswith(sys.argv[1]), cc.__file__; "
             "s = cc.Gen3Sim(); assert s.step(5) == 5; print(cc.data_dir())")
    env.pop("COMPLIANT_DATA_DIR", None)
    out = subprocess.run([sys.executable, "-c", probe, str(target)], check=True, env=dict(env, PYTHONPATH=str(target)),
                         cwd=tmp_path, capture_output=True, text=True).stdout
    assert out.strip().startswith(str(target))
