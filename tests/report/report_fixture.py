"""Studies for the report tests, made by the real binary in a scratch directory.

One database with: branin-ego (single-objective EGO, two runs), zdt1-ego (EHVI EGO, a Pareto front),
hartmann6 (an OLH sample, a kriging fit and a Sobol' run), fast-rotor (configuration 2 at
the BVI condition, fidelity "fast": four OLH designs and the baseline, with hub-load histories),
outcomes (a `command` study with a feasible, two infeasible, two failed, one cancelled and one
queued evaluation) and fast-hhc (the baseline under vibration HHC, baseline_dual_servo_hhc.toml at
fidelity "fast", about 3 s: the HHC history).
Plots of every type are written next to it: the Pareto front, the EGO convergence, the fan plot,
the root locus, the hub-load histories and the disk plots.
"""

import json
import os
import pathlib
import re
import subprocess

SOURCE_DIR = pathlib.Path(os.environ.get("ROTORSTUDY_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("ROTORSTUDY_BINARY", str(SOURCE_DIR / "build/cli/rotorstudy"))
BENCH = SOURCE_DIR / "examples" / "benchmarks"
ROTOR = SOURCE_DIR / "examples" / "rotor"


def rs(directory, *args, check=True):
    result = subprocess.run([BINARY, "--db", str(directory / "t.db"), *map(str, args)],
                            cwd=directory, capture_output=True, text=True)
    if check and result.returncode != 0:
        raise AssertionError(f"rotorstudy {' '.join(map(str, args))} exited "
                             f"{result.returncode}\nstdout: {result.stdout}\nstderr: {result.stderr}")
    return result


def fast_rotor_spec(directory):
    """examples/rotor/demo_ego.toml at fidelity "fast" (about 0.4 s per evaluation)."""
    text = (ROTOR / "demo_ego.toml").read_text()
    text = text.replace('fidelity = "standard"', 'fidelity = "fast"')
    text = text.replace('name = "demo-rotor-ego"', 'name = "fast-rotor"')
    path = directory / "fast_rotor.toml"
    path.write_text(text)
    return path


# A command model: f and the constraint margin g (feasible when g <= 0); fails, as data, where
# x1 > 1.5.
OUTCOMES_MODEL = r'''
import json, sys
x1, x2 = json.load(sys.stdin)["x"]
if x1 > 1.5:
    json.dump({"failed": "x1 above 1.5"}, sys.stdout)
else:
    json.dump({"f": x1 * x1 + x2 * x2, "g": x1 + x2 - 0.5}, sys.stdout)
'''

OUTCOMES_SPEC = '''
[study]
name = "outcomes"
seed = 5
description = "every outcome of an evaluation"

[problem]
kind = "command"
argv = ["/usr/bin/python3", "outcomes_model.py"]
version = "1"
objectives = ["f"]
constraints = ["g"]

[[design_variables]]
name = "x1"
lower = -2.0
upper = 2.0
units = "m"

[[design_variables]]
name = "x2"
lower = -2.0
upper = 2.0
units = "m"

[[outputs]]
name = "f"
units = "m^2"

[[outputs]]
name = "g"
units = "m"
'''

OUTCOME_COUNTS = {"feasible": 1, "infeasible": 2, "failed": 2, "cancelled": 1, "queued": 1}


def outcomes_study(directory):
    """The `outcomes` study: every status and both feasibilities (OUTCOME_COUNTS)."""
    (directory / "outcomes_model.py").write_text(OUTCOMES_MODEL)
    (directory / "outcomes.toml").write_text(OUTCOMES_SPEC)
    rs(directory, "study", "create", "--spec", directory / "outcomes.toml")
    rs(directory, "enqueue", "outcomes", "--point", "-0.5,-0.5", "--point", "0.25,0.5",
       "--point", "1,1", "--point", "1.75,0", "--point", "1.9,-1")
    rs(directory, "worker", "--study", "outcomes", "--until-idle")
    rs(directory, "enqueue", "outcomes", "--point", "-1,-1")
    rs(directory, "cancel", "outcomes")
    rs(directory, "enqueue", "outcomes", "--point", "0,-1")


def fast_hhc_spec(directory):
    """examples/rotor/baseline_dual_servo_hhc.toml at fidelity "fast" (about 3 s)."""
    text = (ROTOR / "baseline_dual_servo_hhc.toml").read_text()
    text = text.replace('fidelity = "standard"', 'fidelity = "fast"')
    text = text.replace('name = "baseline-dual-servo-hhc"', 'name = "fast-hhc"')
    path = directory / "fast_hhc.toml"
    path.write_text(text)
    return path


REPORTED_STUDIES = ["branin-ego", "zdt1-ego", "hartmann6", "fast-rotor", "outcomes", "fast-hhc"]


def build(directory):
    """Makes the studies, their reports (NAME.html) and the plots; returns {name: path}."""
    directory = pathlib.Path(directory)
    rs(directory, "study", "create", "--spec", BENCH / "branin_ego.toml")
    rs(directory, "ego", "run", "branin-ego", "--jobs", "2")
    rs(directory, "ego", "run", "branin-ego", "--jobs", "2", "--max-iterations", "2")  # run 1
    rs(directory, "study", "create", "--spec", BENCH / "zdt1_ego.toml")
    rs(directory, "ego", "run", "zdt1-ego", "--jobs", "2")
    rs(directory, "study", "create", "--spec", BENCH / "hartmann6.toml")
    rs(directory, "sample", "hartmann6", "--olh", "30")
    rs(directory, "study", "create", "--spec", fast_rotor_spec(directory))
    rs(directory, "sample", "fast-rotor", "--olh", "4")
    rs(directory, "enqueue", "fast-rotor", "--design", "baseline")
    rs(directory, "study", "create", "--spec", fast_hhc_spec(directory))
    rs(directory, "enqueue", "fast-hhc", "--design", "baseline")
    rs(directory, "worker", "--jobs", "2", "--until-idle")
    outcomes_study(directory)
    fit = rs(directory, "fit", "hartmann6", "--surrogate", "kriging", "--response", "f", "--json")
    fit_id = str(json.loads(fit.stdout)["id"])
    rs(directory, "gsa", "hartmann6", "--fit", fit_id, "--eliminate", "0.03", "--fix-at", "center")
    files = {}
    for study in REPORTED_STUDIES:
        files[f"report:{study}"] = directory / f"{study}.html"
        rs(directory, "report", study, "--html", files[f"report:{study}"])
    files["pareto"] = directory / "front.svg"
    rs(directory, "pareto", "zdt1-ego", "--plot", files["pareto"])
    files["convergence"] = directory / "convergence.svg"
    rs(directory, "ego", "status", "branin-ego", "--plot", files["convergence"])
    files["convergence-ehvi"] = directory / "convergence_ehvi.svg"
    rs(directory, "ego", "status", "zdt1-ego", "--plot", files["convergence-ehvi"])
    files["fan"] = directory / "fan.svg"
    rs(directory, "blade", "modes", "--spec", ROTOR / "config2_structure.toml", "--plot",
       files["fan"])
    files["root-locus"] = directory / "locus.svg"
    rs(directory, "blade", "stability", "--spec", ROTOR / "config2_structure.toml", "--plot",
       files["root-locus"])
    rs(directory, "eval", "--spec", directory / "fast_rotor.toml", "--design", "baseline",
       "--plot", directory / "eval")
    for name in ["hub_forces", "hub_moments", "tip_deflection", "disk_alpha", "disk_inflow"]:
        files[name] = directory / "eval" / f"{name}.svg"
    return files
