"""Command line of the generator (tools/generate_models.py).

    generate_models.py                 write the eight files into models/
    generate_models.py --check         ... then read them back and run the self-test (check.py)
    generate_models.py --out DIR       write into DIR instead
    generate_models.py --verify        generate into a temporary folder, self-test, and compare byte for
                                       byte with models/; names every file that differs (exit 1)
"""
import argparse
import os
import shutil
import sys
import tempfile

from . import check, data, keyframe, mjcf, robot, urdf
from .kinematics import Tree

MODELS = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "models"))
URDFS = ("gen3.urdf", "gen3_2f85.urdf", "frank.urdf")
MJCFS = ("frank.xml", "frank_flexible.xml", "frank_collision.xml", "frank_pick.xml", "gen3.xml")
FILES = URDFS + MJCFS


def _write(folder, name, text):
    with open(os.path.join(folder, name), "w") as f:
        f.write(text)


def generate(d, folder):
    """Write all files into folder; returns the home keyframe (joint -> rad) and the tool yaw."""
    os.makedirs(folder, exist_ok=True)
    for name, r in zip(URDFS, (robot.build_gen3(d, False), robot.build_gen3(d, True), robot.build_frank(d))):
        _write(folder, name, urdf.urdf_text(r, d))
    # the keyframe and the spring pre-load come from the written frank.urdf, the controller's model
    tree = Tree.from_urdf(os.path.join(folder, "frank.urdf"))
    q_home, yaw = keyframe.home(d, tree)
    frank = robot.build_frank(d)
    _write(folder, "frank.xml", mjcf.mjcf_text(d, frank, "frank.xml", q_home))
    # the collision scenario's plant: frank.xml plus the padded forearm (its own slide joint, so its own keyframe)
    _write(folder, "frank_collision.xml", mjcf.mjcf_text(d, frank, "frank_collision.xml", q_home, obstacle=True))
    # the pick-and-insert scenario's plant: moving right fingers, the pin a free body in its fixture (pick.py)
    _write(folder, "frank_pick.xml", mjcf.mjcf_text(d, frank, "frank_pick.xml", q_home, is_pick=True, pin_yaw=yaw))
    rotors = keyframe.rotor_equilibrium(d, tree, frank, q_home)
    _write(folder, "frank_flexible.xml", mjcf.mjcf_text(d, frank, "frank_flexible.xml", q_home, rotors))
    # the one-arm plant: gen3_2f85.urdf's tree (config/gen3.yaml's model), keyframe at the Kinova home pose
    _write(folder, "gen3.xml", mjcf.gen3_mjcf_text(d, robot.build_gen3(d, True), gen3_home(d)))
    return q_home, yaw


def gen3_home(d):
    """The home keyframe of gen3.xml: the Kinova home pose, {joint name: rad}."""
    return dict(zip(keyframe.ARM_JOINTS, d["gen3"]["kinova_home"]["q"]))


def compare(folder, reference=MODELS):
    """Names of the files whose bytes differ between folder and reference (or are missing in either)."""
    differ = []
    for name in FILES:
        a, b = os.path.join(folder, name), os.path.join(reference, name)
        if not (os.path.exists(a) and os.path.exists(b)):
            differ.append(name)
            continue
        with open(a, "rb") as fa, open(b, "rb") as fb:
            if fa.read() != fb.read():
                differ.append(name)
    return differ


def main(argv=None):
    p = argparse.ArgumentParser(description="Generate the robot description files of models/ from robot_data.yaml.")
    p.add_argument("--out", default=MODELS, help="output folder (default: models/)")
    p.add_argument("--check", action="store_true", help="read the written files back and run the self-test")
    p.add_argument("--verify", action="store_true",
                   help="generate into a temporary folder, self-test, and compare with the committed models/")
    args = p.parse_args(argv)
    d = data.load()
    folder = tempfile.mkdtemp(prefix="models-") if args.verify else args.out
    try:
        q_home, yaw = generate(d, folder)
        print("wrote", ", ".join(os.path.join(os.path.relpath(folder) if not args.verify else "<tmp>", f) for f in FILES))
        print("home keyframe (tool x axis yaw %.4f rad):" % yaw)
        for side in ("right", "left"):
            print("  %-6s " % (side + ":") + " ".join("%.6f" % q_home["%s_joint_%d" % (side, i)] for i in range(1, 8)))
        if (args.check or args.verify) and not check.run(d, folder, q_home):
            print("SELF-TEST FAILED")
            return 1
        if args.check or args.verify:
            print("self-test passed")
        if args.verify:
            differ = compare(folder)
            for name in differ:
                print("DIFFERS from the generator's output: models/%s (run /usr/bin/python3 tools/generate_models.py"
                      " and commit the result, or fix the generator)" % name)
            if differ:
                return 1
            print("models/ is up to date: all %d files are byte-identical to the generator's output" % len(FILES))
    finally:
        if args.verify:
            shutil.rmtree(folder, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
