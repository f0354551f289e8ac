#!/usr/bin/python3
"""Optuna 3.1 (Debian python3-optuna) TPE on the problems of `ego_analytic single` (issue 19 item
3): Branin, Goldstein-Price, Hartmann 3 and 6 on their registry domains, evaluations until the best
value is within 1 % of |f*| of the known optimum, budget 150 (250 for Hartmann 6), sampler at its
defaults (10 random startup trials) with seed = 0..seeds-1; a miss counts as more than the budget
in the median. `ego_analytic single optuna=1` runs it after its own table.

    /usr/bin/python3 bench/ego/optuna_single.py [seeds=10] [functions=branin,goldstein-price,...]
"""
import math
import statistics
import sys
import warnings

import optuna

warnings.filterwarnings("ignore")

H3_A = [[3.0, 10, 30], [0.1, 10, 35], [3.0, 10, 30], [0.1, 10, 35]]
H3_P = [[0.3689, 0.1170, 0.2673], [0.4699, 0.4387, 0.7470], [0.1091, 0.8732, 0.5547],
        [0.03815, 0.5743, 0.8828]]
H6_A = [[10, 3, 17, 3.5, 1.7, 8], [0.05, 10, 17, 0.1, 8, 14], [3, 3.5, 1.7, 10, 17, 8],
        [17, 8, 0.05, 10, 0.1, 14]]
H6_P = [[0.1312, 0.1696, 0.5569, 0.0124, 0.8283, 0.5886],
        [0.2329, 0.4135, 0.8307, 0.3736, 0.1004, 0.9991],
        [0.2348, 0.1451, 0.3522, 0.2883, 0.3047, 0.6650],
        [0.4047, 0.8828, 0.8732, 0.5743, 0.1091, 0.0381]]
ALPHA = [1.0, 1.2, 3.0, 3.2]


def hartmann(x, a, p):
    return -sum(ALPHA[i] * math.exp(-sum(a[i][j] * (x[j] - p[i][j]) ** 2 for j in range(len(x))))
                for i in range(4))


def branin(x):
    x1, x2 = x
    return ((x2 - 5.1 / (4 * math.pi ** 2) * x1 ** 2 + 5 / math.pi * x1 - 6) ** 2 +
            10 * (1 - 1 / (8 * math.pi)) * math.cos(x1) + 10)


def goldstein_price(x):
    x1, x2 = x
    a = 1 + (x1 + x2 + 1) ** 2 * (19 - 14 * x1 + 3 * x1 ** 2 - 14 * x2 + 6 * x1 * x2 + 3 * x2 ** 2)
    b = 30 + (2 * x1 - 3 * x2) ** 2 * (18 - 32 * x1 + 12 * x1 ** 2 + 48 * x2 - 36 * x1 * x2 +
                                       27 * x2 ** 2)
    return a * b


# name: (function, bounds, f* as in engine/problem/benchmarks, budget)
PROBLEMS = {
    "branin": (branin, [(-5.0, 10.0), (0.0, 15.0)], 5.0 / (4.0 * math.pi), 150),
    "goldstein-price": (goldstein_price, [(-2.0, 2.0)] * 2, 3.0, 150),
    "hartmann3": (lambda x: hartmann(x, H3_A, H3_P), [(0.0, 1.0)] * 3, -3.86277978733266, 150),
    "hartmann6": (lambda x: hartmann(x, H6_A, H6_P), [(0.0, 1.0)] * 6, -3.32236801141551, 250),
}


def run(name, seed):
    f, bounds, fstar, budget = PROBLEMS[name]
    target = fstar + 0.01 * abs(fstar)
    study = optuna.create_study(sampler=optuna.samplers.TPESampler(seed=seed))
    hit = [None]

    def objective(trial):
        x = [trial.suggest_float(f"x{i}", lo, hi) for i, (lo, hi) in enumerate(bounds)]
        v = f(x)
        if hit[0] is None and v <= target:
            hit[0] = trial.number + 1
            trial.study.stop()
        return v

    study.optimize(objective, n_trials=budget)
    return hit[0], budget


def main():
    args = dict(a.split("=", 1) for a in sys.argv[1:] if "=" in a)
    seeds = int(args.get("seeds", 10))
    names = args.get("functions", ",".join(PROBLEMS)).split(",")
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    print(f"\nOptuna {optuna.__version__} TPE (defaults), {seeds} seeds\n")
    print("| function | budget | evaluations to 1 % per seed | median | reached |\n|---|---|---|---|---|")
    for name in names:
        results = [run(name, s) for s in range(seeds)]
        budget = results[0][1]
        hits = [n for n, _ in results if n is not None]
        med = statistics.median([n if n is not None else 1e9 for n, _ in results])
        cells = " ".join(str(n) if n is not None else f">{budget}" for n, _ in results)
        print(f"| {name} | {budget} | {cells} | {int(med) if med < 1e8 else '> budget'} | "
              f"{len(hits)}/{seeds} |", flush=True)


if __name__ == "__main__":
    main()
