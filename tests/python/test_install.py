# `cmake --install` puts the package in <prefix>/<site dir> with the data in <prefix>/share: importable
# from there, relocatable (the prefix moved after installing), no build-tree path in what is installed.
import os
import re
import shutil
import subprocess
import sys

from conftest import build_dir


def install_dir():
    cache = (build_dir() / "CMakeCache.txt").read_text()
    return re.search(r"^COMPLIANT_PYTHON_INSTALL_DIR:STRING=(.*)$", cache, re.M).group(1)


def test_installed_package_is_relocatable(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", str(build_dir()), "--prefix", str(prefix)], check=True,
                   capture_output=True, timeout=120)
    site = install_dir()
    package = prefix / site / "compliant_control"
    assert sorted(p.name for p in package.iterdir() if not p.name.startswith("_core")) == \
        ["__init__.py", "_paths.py", "env.py", "py.typed"]  # py.typed: the PEP 561 marker for _core.pyi
    assert any(p.name.startswith("_core") and p.suffix == ".so" for p in package.iterdir())
    assert (package / "_core.pyi").exists()
    for f in package.iterdir():
        if f.suffix == ".py":
            assert str(build_dir()) not in f.read_text(), f
    moved = tmp_path / "moved"
    shutil.move(str(prefix), str(moved))
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "COMPLIANT_DATA_DIR")}
    env["PYTHONPATH"] = str(moved / site)
    code = ("import compliant_control as cc, numpy as np\n"
            "print(cc.__file__)\nprint(cc.data_dir())\n"
            "s = cc.load_setup('frank')\nprint(s.arm('left').model.dof)\n"
            "sim = cc.FrankSim('tracking')\nsim.step(10)\nprint(sim.observe()['cycles'])\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=tmp_path,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.split()
    assert lines[0].startswith(str(moved / site))
    assert lines[1] == str(moved / "share" / "compliant_control")
    assert lines[2:] == ["7", "10"]
