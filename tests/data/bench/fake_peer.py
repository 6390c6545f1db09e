"""A fake peer planner: prints the fixed plan of plans.py for a problem in the output
format of SMTPlan+, ENHSP or Nyx, or that planner's words for "no plan".

Usage: fake_peer.py smtplan|enhsp|nyx DOMAIN PROBLEM
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from plans import PLANS, key  # noqa: E402


def smtplan(plan, folder):
    if plan is None:
        return "\r" * 30 + "No plan found in 10 happenings\n"
    lines = [f"{t}{'?' if float(t) > 100 else ''}:\t({name}) [{d or '0.0'}]" for t, name, d in plan]
    return "\r" * 30 + "\r\n".join(lines) + "\r\n"


PROCESSES = {"car-linear": "moving"}     # what ENHSP prints besides the actions, per folder


def enhsp(plan, folder):
    head = "Domain parsed\nProblem parsed\nGrounding..\nGrounding Time: 66\n|A|:4\n|P|:1\n|E|:1\n"
    if plan is None:
        return head + "Problem unsolvable\n"
    lines = []
    for t, name, d in plan:      # ENHSP prints the processes and events that fire, and its waits
        lines.append(f"{t}: ({name})" + (f" [{d}]" if d else ""))
        if folder in PROCESSES:
            lines.append(f"{t}: ({PROCESSES[folder]})")
        lines.append(f"{t}: -----waiting---- [{t}]")
    return (head + "Problem Solved\n\nFound Plan:\n" + "\n".join(lines) + "\n\nPlan-Length:9\n"
            "Elapsed Time: 32.0\nPlanning Time (msec): 1475\n")


def nyx(plan, folder):
    if plan is None:
        return "No Plan Found!\n"
    def call(name):
        schema, *args = name.split()
        return f"{schema}({', '.join(args)})" if args else schema
    return "".join(f"{float(t):10.3f}:\t{call(name)}\t[{d or '0.0'}]\n" for t, name, d in plan)


if __name__ == "__main__":
    style, domain, problem = sys.argv[1:]
    instance = key(problem)
    write = {"smtplan": smtplan, "enhsp": enhsp, "nyx": nyx}[style]
    sys.stdout.write(write(PLANS.get(instance), instance.split("/")[0]))
