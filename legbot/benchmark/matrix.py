"""Which methods run on which robots: the method x robot table of a suite, and one cell as YAML.

    python -m legbot.benchmark.matrix scenarios/benchmark/suite.yaml
    python -m legbot.benchmark.matrix scenarios/benchmark/suite.yaml --cell hyq/titan8/flat --seed 1000 > cell.yaml

The first prints, per (method, robot), ``runs`` (on every course of the suite), ``runs on N/M
courses`` with the first course's reason, or the one-line reason the method cannot run on the
robot; the second writes one cell's scenario, ready for `legbot run`.
"""

import argparse
import sys

import yaml

from legbot.benchmark.cells import cell_scenario
from legbot.benchmark.suite import Cell, load_suite
from legbot.errors import UserError


def cell_outcomes(suite, seed=None):
    """Cell -> scenario mapping or reason string, for every cell of ``suite`` with ``seed``
    (default: the suite's first seed)."""
    seed = suite.seeds[0] if seed is None else seed
    return {cell: cell_scenario(suite, cell, seed) for cell in suite.cells()}


def method_robot_rows(suite, outcomes):
    """[(method, robot, text)]: 'runs', 'runs on N/M courses (course: reason)' or the reason."""
    rows = []
    for method in suite.methods:
        for robot in suite.robots:
            results = {c: outcomes[Cell(method, robot, c)] for c in suite.courses}
            refused = {c: r for c, r in results.items() if isinstance(r, str)}
            if not refused:
                text = "runs"
            elif len(refused) == len(results):
                text = next(iter(refused.values()))
            else:
                course, reason = next(iter(refused.items()))
                text = f"runs on {len(results) - len(refused)}/{len(results)} courses ({course}: {reason})"
            rows.append((method, robot, text))
    return rows


def markdown_table(suite, rows):
    """The rows as a Markdown table, methods down, robots across."""
    cells = {(m, r): t.replace("|", "\\|") for m, r, t in rows}
    lines = ["| method | " + " | ".join(suite.robots) + " |", "|---|" + "---|" * len(suite.robots)]
    for method in suite.methods:
        lines.append(f"| {method} | " + " | ".join(cells[method, r] for r in suite.robots) + " |")
    return "\n".join(lines)


def main(argv=None):
    """Print the method x robot table of a suite, or one cell's scenario YAML."""
    parser = argparse.ArgumentParser(prog="python -m legbot.benchmark.matrix", description=__doc__.split("\n")[0])
    parser.add_argument("suite")
    parser.add_argument("--cell", help="METHOD/ROBOT/COURSE: print this cell's scenario YAML")
    parser.add_argument("--seed", type=int, help="seed (default: the suite's first)")
    args = parser.parse_args(argv)
    try:
        suite = load_suite(args.suite)
        if args.cell:
            parts = args.cell.split("/")
            if len(parts) != 3:
                raise UserError(f"--cell {args.cell}: expected METHOD/ROBOT/COURSE")
            result = cell_scenario(suite, Cell(*parts), suite.seeds[0] if args.seed is None else args.seed)
            if isinstance(result, str):
                raise UserError(f"--cell {args.cell}: cannot run: {result}")
            sys.stdout.write(yaml.safe_dump(result, sort_keys=False))
            return 0
        print(markdown_table(suite, method_robot_rows(suite, cell_outcomes(suite, args.seed))))
    except UserError as exc:
        print("\n".join(exc.problems), file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
